// `thermodem run`: a scenario's sample, stages, time series and summary.
#pragma once

#include "checkpoints/checkpoint.hpp"
#include "scenario/scenario.hpp"

#include <filesystem>
#include <optional>
#include <vector>
#include "analysis/fabric.hpp"

#include <nlohmann/json.hpp>
#include <CLI/CLI.hpp>

namespace thermodem {

// Checkpoints of schedule stages (the only stages that checkpoint): DIR/checkpoints/
// <iteration>.h5 at the start of the stage and at the first advance boundary after every
// `every_iterations` iterations or `every_seconds` of wall time, the newest `keep` kept;
// DIR/checkpoints/final.h5 at the end of every schedule stage.
struct CheckpointOptions {
  std::uint64_t every_iterations = 0;  // 0: none by iteration count
  double every_seconds = 0;            // 0: none by wall time
  std::size_t keep = 3;
  // Master times [s]: a checkpoint DIR/checkpoints/t<time>.h5 at the first advance boundary at
  // or after each (the turning points of a thermal cycle, to branch from); never pruned.
  std::vector<double> at_master_times_s;
  bool enabled() const { return every_iterations > 0 || every_seconds > 0 || !at_master_times_s.empty(); }
};

struct RunOptions {
  std::filesystem::path out_dir;  // created if missing
  int threads = -1;               // -1: the scenario's setting (resume: the checkpoint's)
  bool quiet = false;             // no result lines on stdout
  CheckpointOptions checkpoints;
  // Resolves the scenario's relative paths on resume (stored in the checkpoints' /meta);
  // empty: the scenario file's folder (the current folder for the bundled default).
  std::filesystem::path scenario_directory;
};

// Builds or loads the scenario's sample (with a progress line) and its statistics, then
// places the scenario's inclusions (sample.inclusions) if any; their report goes to
// `inclusions` when given (left empty without sample.inclusions).
dem::SampleGeometry obtain_sample(const dem::Scenario& scenario, dem::SampleStats& stats,
                                  std::optional<dem::InclusionReport>* inclusions = nullptr);

// The fabric keys of `thermodem pack --json` and `thermodem bench --json`: fabric_eigenvalues,
// fabric_spread, fabric_deviatoric_norm and their interior_* twins, interior_elements,
// interior_coordination, interior_bonds.
nlohmann::json fabric_json(const dem::SampleFabric& f);

// The scenario `thermodem run [FILE] --set ...` runs: FILE with the KEY=VALUE overrides, or
// the bundled default (scenarios/default.yaml, compiled in) when FILE is empty.
dem::Scenario scenario_to_run(const std::string& file, const std::vector<std::string>& sets);
// Its output folder when --out is not given: out/<name>.
std::filesystem::path default_out_dir(const dem::Scenario& scenario);

// Runs every stage; writes timeseries.csv and summary.json into out_dir; returns the summary.
nlohmann::json run_scenario(const dem::Scenario& scenario, const RunOptions& options);

// --checkpoint-every, --checkpoint-seconds, --keep on `cmd`.
void add_checkpoint_options(CLI::App& cmd, CheckpointOptions& ck);

// What `resume` and `branch` share: the checkpoint (a file, or a run folder: its newest
// complete checkpoint), --out, --threads and the checkpoint options.
struct ContinueArgs {
  std::string checkpoint;
  std::string out;
  int threads = -1;  // -1: the checkpoint's setting
  CheckpointOptions checkpoints;
  RunOptions run_options() const;
};
// Declares them on `cmd`, the checkpoint as its first positional argument.
void add_continue_options(CLI::App& cmd, ContinueArgs& a);

// Continues a run from a checkpoint: rebuilds the engine and the stepper from it, finishes
// the schedule stage it was written in (from its master time), then runs the later stages.
// `scenario` is the checkpoint's scenario text, parsed.
nlohmann::json resume_scenario(const dem::Scenario& scenario, const dem::Checkpoint& checkpoint,
                               const RunOptions& options);

// Reads a checkpoint and parses its scenario (origin: the checkpoint's path; relative paths
// from /meta/scenario_directory, else the checkpoint's folder). Throws CheckpointError or
// ScenarioError.
dem::Scenario scenario_of(const dem::Checkpoint& checkpoint, const std::filesystem::path& file);

// Stepper and engine states must agree bitwise; `threads` and /meta are not physics.
// Returns true when a and b are the same state.
bool same_physics(dem::Checkpoint a, dem::Checkpoint b);

}  // namespace thermodem
