// What a run reports: the summary's analytic references, the per-stage lines on stdout,
// and breaks.csv.
#pragma once

#include "engine/engine.hpp"
#include "scenario/scenario.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace thermodem {

// Hashin-Shtrikman bounds at `fraction` and Selsing's pressure for the scenario's total
// cooling, when the scenario gives reference phases.
void add_references(const dem::Scenario& sc, double fraction, nlohmann::json& summary);
void print_references(const nlohmann::json& summary);
void summarise_stage(const nlohmann::json& stage_result, nlohmann::json& summary);
void print_stage_results(const nlohmann::json& stages);
void write_breaks(const dem::Engine& engine, const std::filesystem::path& file);

}  // namespace thermodem
