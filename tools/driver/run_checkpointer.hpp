// A run of a scenario's stages as the driver carries it from stage to stage (Run), and the
// checkpoints it writes on the way (Checkpointer: numbered ones every N iterations or M
// seconds, pruned to the newest K; at master times; final.h5). Internal to tools/driver/run.cpp
// and its stage runners.
#pragma once

#include "driver/history_log.hpp"
#include "driver/progress.hpp"
#include "driver/run.hpp"
#include "driver/run_guards.hpp"
#include "driver/timeseries.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper_state.hpp"
#include "thermodem/virtual_tests/stage_state.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace thermodem {

using RunClock = std::chrono::steady_clock;

// What a run carries from stage to stage: options, outputs, checkpoints.
struct Run {
  const dem::Scenario& sc;
  const RunOptions& opt;
  RunClock::time_point wall0;
  std::string run_id;
  nlohmann::json results;  // {"sample": ..., "stages": [...]}
  nlohmann::json timing_stages = nlohmann::json::array();
  // The stepper of the running schedule stage, or of the last one (defaults when none ran):
  // carried by every checkpoint, so that a branch from any of them continues its chain.
  dem::StepperState stepper;
  TimeSeries& ts;
  HistoryLog& history;
  Progress& progress;
  Guards& guards;
  double static_first_break_K = 0;  // the running stage's static first-break prediction (timings.json)
};

// Writes a run's checkpoints and prunes the numbered ones to the newest K.
class Checkpointer {
 public:
  Checkpointer(Run& run, std::uint64_t iteration);
  bool enabled() const { return run_.opt.checkpoints.enabled(); }

  // At the start of stage k, before anything of it ran.
  void stage_start(std::size_t k, const dem::Engine& e, double master_time_s);
  // A resumed stage k at master time t: only the at-times after t are still to come.
  void stage_resumed(double master_time_s);
  // After an iteration (a schedule stage: an advance) of stage k whose state is now `s`;
  // `last`: the stage's last one (the next stage's start or final.h5 follows at the same
  // iteration, so no numbered checkpoint here).
  void after_step(std::size_t k, const dem::Engine& e, const dem::StepperState* st, const dem::StageState& s,
                  bool last);
  // The end of the run: final.h5.
  void final(const dem::Engine& e);
  // Checkpoints written and seconds spent writing them since the last call.
  std::pair<std::size_t, double> take_counts();

 private:
  void numbered(std::size_t k, const dem::Engine& e, const dem::StepperState* st, const dem::StageState& s);
  void write(std::size_t k, const dem::Engine& e, const dem::StepperState* st, const dem::StageState& s,
             const std::filesystem::path& file);
  // Removes the oldest numbered checkpoints beyond `keep`. The folder holds this run's only
  // (claim_run_folder; a resume in place removed those past its checkpoint).
  void prune();

  Run& run_;
  RunClock::time_point last_write_;
  std::filesystem::path dir_;
  std::uint64_t next_iteration_ = std::numeric_limits<std::uint64_t>::max();
  std::size_t written_ = 0;
  double write_seconds_ = 0;
  std::vector<double> pending_times_;  // of --checkpoint-at, +inf once written
  bool started_ = false;               // a stage started (CheckpointOptions::at_start)
};

}  // namespace thermodem
