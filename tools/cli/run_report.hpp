// What a run reports: the summary's analytic references, the per-stage lines on stdout,
// and breaks.csv.
#pragma once

#include "engine/engine.hpp"
#include "scenario/scenario.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace thermodem {

// Hashin-Shtrikman bounds at `fraction` and, when the scenario's stages starting at T_start_K
// cool below it, Selsing's pressure for that cooling (selsing_cooling_K), when the scenario
// gives reference phases.
void add_references(const dem::Scenario& sc, double fraction, double T_start_K, nlohmann::json& summary);
void print_references(const nlohmann::json& summary);
void summarise_stage(const nlohmann::json& stage_result, nlohmann::json& summary);
// `timings`: the timings.json entries ("stage": index) of the stages run by this process.
void print_stage_results(const nlohmann::json& stages, const nlohmann::json& timings);
void write_breaks(const dem::Engine& engine, const std::filesystem::path& file);

}  // namespace thermodem
