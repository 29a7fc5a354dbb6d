// The JSON records of a run (summary.json, the checkpoints' /run/results): each stage kind's
// result and the sample's figures (and, declared in driver/run.hpp, the fabric keys).
#pragma once

#include "thermodem/analysis/fabric.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace thermodem {

nlohmann::json dilatometry_json(const dem::DilatometryResult& r, const dem::DilatometryStage& d);
nlohmann::json tensile_json(const dem::TensileResult& r, const dem::TensileStage& t);
nlohmann::json schedule_json(const dem::ScheduleResult& r);
// The summary's figures of the sample and its references, fixed at the start of a run (and
// carried by its checkpoints, so that a resumed run reports them as the uninterrupted one).
nlohmann::json sample_json(const dem::Scenario& sc, const dem::Engine& engine, const dem::SampleStats& stats,
                           const std::optional<dem::InclusionReport>& inclusions,
                           const std::optional<dem::NotchReport>& notch);

}  // namespace thermodem
