// The driver (tools/driver/, the library under the `thermodem` commands and the Python module's
// run()): `thermodem run`, `resume` and `branch`: a scenario's sample, its stages as resumable runners,
// checkpoints in every stage kind, and the run folder's outputs (summary.json, timings.json,
// timeseries.csv/.h5, history.csv/.h5, breaks.csv, snapshots).
#pragma once

#include "driver/progress.hpp"
#include "driver/run_folder.hpp"
#include "thermodem/analysis/fabric.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/core/thread_team.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/stepper_factory.hpp"

#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

namespace thermodem {

// Checkpoints of a run, in every stage kind, at iteration boundaries (a schedule stage's are its
// advance boundaries): DIR/checkpoints/<iteration>.h5 at the start of each stage and at the first
// boundary after every `every_iterations` iterations or `every_seconds` of wall time, the newest
// `keep` kept; DIR/checkpoints/t<time>.h5 at the first advance boundary of a schedule stage at or
// after each master time of `at_master_times_s` (master time exists only in schedule stages; a
// scenario without one refuses them); DIR/checkpoints/final.h5 at the end of every run.
struct CheckpointOptions {
  std::uint64_t every_iterations = 0;  // 0: none by iteration count
  double every_seconds = 0;            // 0: none by wall time
  std::size_t keep = 3;
  std::vector<double> at_master_times_s;  // never pruned: the turning points of a cycle, to branch from
  // A numbered checkpoint at the start of the first stage run even with none of the above: a
  // branch's start, from which `thermodem replay` re-runs it.
  bool at_start = false;
  bool enabled() const { return every_iterations > 0 || every_seconds > 0 || !at_master_times_s.empty(); }
};

struct RunOptions {
  std::filesystem::path out_dir;  // created if missing; must not hold another run's files
  int threads = -1;               // -1: the scenario's setting (resume: the checkpoint's)
  bool exact_threads = false;     // exactly `threads` (> 0) threads, not sized (Engine::pin_threads)
  bool quiet = false;             // no result lines on stdout
  ProgressSettings progress;      // the progress lines on stderr (--quiet: none)
  bool force = false;             // clear another run's files from out_dir first
  FolderOptionNames names;        // how its messages name out_dir and force (CLI or Python)
  CheckpointOptions checkpoints;
  // Resolves the scenario's relative paths on resume (stored in the checkpoints' /meta);
  // empty: the scenario file's folder (the current folder for the bundled default).
  std::filesystem::path scenario_directory;
  // resume: continue the outputs written up to the checkpoint (false: the outputs start at the
  // checkpoint, as replay compares them)
  bool restore_outputs = true;
  // run: a sample.build goes through this sample cache folder (setup/sample_cache.hpp); empty: none
  std::filesystem::path sample_cache;
};

// Builds (with a progress line) or loads the scenario's sample and its statistics, with its
// inclusions and notch (setup/scenario_setup.hpp): a sample without an engine (pack, bench).
dem::SampleGeometry obtain_sample(const dem::Scenario& scenario, dem::SampleStats& stats);
// The scenario's engine from the one factory (setup/stepper_factory.hpp), its sample built with
// a progress line (through `cache` when given: make_sample).
dem::ScenarioEngine obtain_engine(const dem::Scenario& scenario, int threads, dem::SampleCache* cache = nullptr);

// The fabric keys of `thermodem pack --json` and `thermodem bench --json`: fabric_eigenvalues,
// fabric_spread, fabric_deviatoric_norm and their interior_* twins, interior_elements,
// interior_coordination, interior_bonds.
nlohmann::json fabric_json(const dem::SampleFabric& f);

// The scenario `thermodem run [FILE] --set ...` runs: FILE with the KEY=VALUE overrides, or
// the bundled default (scenarios/default.yaml, compiled in) when FILE is empty.
dem::Scenario scenario_to_run(const std::string& file, const std::vector<std::string>& sets);
// Its output folder when --out is not given: out/<name>.
std::filesystem::path default_out_dir(const dem::Scenario& scenario);

// Runs every stage into out_dir; returns the summary.
nlohmann::json run_scenario(const dem::Scenario& scenario, const RunOptions& options);

using dem::kMaxThreads;  // --threads, a scenario's `threads` and Python's threads=

// Continues a run from its checkpoint `file` (read as `checkpoint`): the stage it was written
// in from where it was, then the later stages; the outputs continue those of the checkpoint's
// run folder (in place when options.out_dir is that folder). `scenario` is the checkpoint's
// scenario text, parsed.
nlohmann::json resume_scenario(const dem::Scenario& scenario, const dem::Checkpoint& checkpoint,
                               const std::filesystem::path& file, const RunOptions& options);

// A new run from a checkpoint's state under `scenario` (the checkpoint's with its stages
// replaced by a schedule): its stepper history continues the checkpoint's chain.
nlohmann::json branch_scenario(const dem::Scenario& scenario, const dem::Checkpoint& checkpoint,
                               const std::filesystem::path& file, const RunOptions& options);

// Reads a checkpoint and parses its scenario (origin: the checkpoint's path; relative paths
// from /meta/scenario_directory, else the checkpoint's folder). Throws CheckpointError or
// ScenarioError.
dem::Scenario scenario_of(const dem::Checkpoint& checkpoint, const std::filesystem::path& file);

// Stepper and engine states must agree bitwise; `threads` and /meta are not physics.
// Returns true when a and b are the same state.
bool same_physics(dem::Checkpoint a, dem::Checkpoint b);

}  // namespace thermodem
