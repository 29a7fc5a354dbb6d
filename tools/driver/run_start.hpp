// Where a run starts, and the one function that runs from there: a fresh run (run.cpp), a
// resumed one and a branch (resume_branch.cpp) differ only in their Start.
#pragma once

#include "driver/run.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/virtual_tests/stage_state.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace thermodem {

// Where a run starts: a fresh sample, a checkpoint to continue (resume) or to branch from.
struct Start {
  std::unique_ptr<dem::Engine> engine;
  std::size_t stage_index = 0;
  dem::StageState stage;                    // kind none: stage_index starts afresh
  dem::StepperState stepper;                 // the last schedule stage's stepper (none ran: defaults)
  nlohmann::json results;                              // {"sample": {...}, "stages": [...]}
  nlohmann::json sample_timing;              // run: where its sample came from, in how long (timings.json "sample")
  std::string run_id;
  std::string command;                       // run, resume, branch
  const dem::Checkpoint* from = nullptr;     // the checkpoint continued or branched from
  std::filesystem::path from_file;
  std::filesystem::path source_dir;                       // the run folder of `from` (outputs to continue), if known
  bool restore_timeseries = false, restore_history = false, restore_snapshots = false;
  // The scenario's own physics warnings: a fresh run's from its engine's factory
  // (dem::ScenarioEngine::warnings), a resumed or branched one's dem::calibration_warnings.
  std::vector<dem::GuardWarning> scenario_warnings;
};

// Runs the scenario's stages from `start` into opt.out_dir (its outputs, checkpoints, summary);
// wall0: when the command started (the summary's wall time).
nlohmann::json run_from(const dem::Scenario& sc, RunOptions opt, Start start,
                        std::chrono::steady_clock::time_point wall0);

// Where a fresh run's sample came from (timings.json "sample"): source (built, cache or file),
// setup_s (sample and engine), and with a `cache` folder its file and read_s (a hit) or build_s
// (a miss: packing, bonds and the write), packing_s of a build. Unless `quiet`, a cache's line on
// stdout; its warning, if any, on stderr.
nlohmann::json sample_source(const dem::Scenario& sc, const dem::SampleCache& cache, const dem::SampleStats& stats,
                             double setup_s, bool quiet);

// The kind of a scenario stage.
dem::StageKind kind_of(const dem::Stage& s);
// Whether the scenario has a thermal stage (its time series then has the thermal columns).
bool has_thermal_stage(const dem::Scenario& sc);
// --checkpoint-at counts master time, which only schedule stages have: throws
// std::invalid_argument when it is given to a scenario without one.
void check_checkpoint_options(const dem::Scenario& sc, const CheckpointOptions& ck);
// The references of a run whose stages start at T_start_K (bounds at the sample's inclusion
// fraction, Selsing's pressure for the cooling the stages do), into its "sample" record.
void set_references(const dem::Scenario& sc, double T_start_K, nlohmann::json& sample);

}  // namespace thermodem
