// `thermodem resume CHECKPOINT --out DIR [--threads T]`: continues a run from a checkpoint to
// the end of its schedule stage, then runs the scenario's later stages.
#include "cli/commands.hpp"
#include "cli/run.hpp"

namespace thermodem {

void add_resume_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("resume", "continue a run from a checkpoint to the end of its schedule");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto ck = std::make_shared<CheckpointOptions>();
  cmd->add_option("checkpoint", *file, "checkpoint file (DIR/checkpoints/<iteration>.h5)")->required();
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--threads", *threads, "OpenMP threads (default: the checkpoint's setting)");
  add_checkpoint_options(*cmd, *ck);
  cmd->callback([&exit_code, file, out, threads, ck] {
    exit_code = guarded([&] {
      const dem::Checkpoint c = dem::read_checkpoint(*file);
      const dem::Scenario sc = scenario_of(c, *file);
      RunOptions opt;
      opt.out_dir = *out;
      opt.threads = *threads;
      opt.checkpoints = *ck;
      resume_scenario(sc, c, opt);
    });
  });
}

}  // namespace thermodem
