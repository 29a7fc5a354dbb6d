// What a run reports: the summary's analytic references, the per-stage lines on stdout,
// and breaks.csv.
#pragma once

#include "thermodem/engine/engine.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace thermodem {

// Hashin-Shtrikman bounds at `fraction` and, when the scenario's stages starting at T_start_K
// cool below it, Selsing's pressure for that cooling (selsing_cooling_K), when the scenario
// gives reference phases.
void add_references(const dem::Scenario& sc, double fraction, double T_start_K, nlohmann::json& summary);
void print_references(const nlohmann::json& summary);
void summarise_stage(const nlohmann::json& stage_result, nlohmann::json& summary);
// A finished stage's result lines (`stage_result`: its summary.json stage record); `timing`: its
// timings.json entry when this process ran it (the checkpoints written), else null.
void print_stage_result(const nlohmann::json& stage_result, const nlohmann::json& timing);
void write_breaks(const dem::Engine& engine, const std::filesystem::path& file);

}  // namespace thermodem
