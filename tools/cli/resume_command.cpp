// `thermodem resume CHECKPOINT|RUN_DIR --out DIR [--threads T]`: continues a run from a
// checkpoint (given, or the newest complete one of a run folder) to the end of its schedule
// stage, then runs the scenario's later stages.
#include "cli/checkpoint_files.hpp"
#include "cli/commands.hpp"
#include "cli/run.hpp"

#include <cstdio>

namespace thermodem {

void add_resume_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("resume", "continue a run from a checkpoint to the end of its schedule");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto ck = std::make_shared<CheckpointOptions>();
  cmd->add_option("checkpoint", *file, "checkpoint file (DIR/checkpoints/<iteration>.h5), or a run folder DIR: its newest complete checkpoint")->required();
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--threads", *threads, "OpenMP threads (default: the checkpoint's setting)");
  add_checkpoint_options(*cmd, *ck);
  cmd->callback([&exit_code, file, out, threads, ck] {
    exit_code = guarded([&] {
      const FoundCheckpoint found = find_checkpoint(*file);
      const dem::Checkpoint& c = found.checkpoint;
      if (found.file != *file) std::printf("resuming from %s\n", found.file.c_str());
      const dem::Scenario sc = scenario_of(c, found.file);
      RunOptions opt;
      opt.out_dir = *out;
      opt.threads = *threads;
      opt.checkpoints = *ck;
      resume_scenario(sc, c, opt);
    });
  });
}

}  // namespace thermodem
