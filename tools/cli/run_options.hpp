// The options `run`, `resume`, `branch`, `replay` and `calibrate` share, declared on a CLI11
// command and turned into the driver's RunOptions (driver/run.hpp).
#pragma once

#include "driver/run.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace thermodem {

// --threads N on `cmd`: the engine's threads, 0 = all the CPUs (OMP_NUM_THREADS, else the
// machine's), at most 4096 as in a scenario; `when_absent` says what not giving it means.
// Any other value (a negative one included) is exit 2 naming the option.
CLI::Option* add_threads_option(CLI::App& cmd, int& threads, const std::string& when_absent);

// --threads N and --exact-threads (exactly N >= 1 threads, not sized by measurement) of `run`,
// `resume` and `branch`; apply() refuses --exact-threads without an N >= 1 (exit 2).
struct ThreadArgs {
  int threads = -1;  // -1: the scenario's or the checkpoint's setting
  bool exact = false;
  void apply(RunOptions& opt) const;
};
void add_thread_options(CLI::App& cmd, ThreadArgs& a, const std::string& when_absent);

// --checkpoint-every, --checkpoint-seconds, --keep, --checkpoint-at on `cmd`.
void add_checkpoint_options(CLI::App& cmd, CheckpointOptions& ck);

// --quiet and --progress-every of run, resume and branch.
struct OutputArgs {
  bool quiet = false;
  double progress_every_s = 10;
  void apply(RunOptions& opt) const;
};
void add_output_options(CLI::App& cmd, OutputArgs& a);

// What `resume` and `branch` share: the checkpoint (a file, or a run folder: its newest
// complete checkpoint), --out, --threads, --exact-threads, --force and the checkpoint options.
struct ContinueArgs {
  std::string checkpoint;
  std::string out;
  ThreadArgs team;
  bool force = false;
  CheckpointOptions checkpoints;
  OutputArgs output;
  RunOptions run_options() const;
};
// Declares them on `cmd`, the checkpoint as its first positional argument.
void add_continue_options(CLI::App& cmd, ContinueArgs& a);

}  // namespace thermodem
