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
  auto via_buffer = std::make_shared<bool>(false);
  cmd->add_flag("--via-buffer", *via_buffer,
                "pass the state through a Boost.Serialization buffer (the FMU's state encoding) before "
                "resuming: a check that both encodings carry the same state");
  add_checkpoint_options(*cmd, *ck);
  cmd->callback([&exit_code, file, out, threads, ck, via_buffer] {
    exit_code = guarded([&] {
      FoundCheckpoint found = find_checkpoint(*file);
      if (*via_buffer) {
        const std::vector<std::byte> buffer = dem::serialize_checkpoint(found.checkpoint);
        found.checkpoint = dem::deserialize_checkpoint(buffer.data(), buffer.size());
        std::printf("state passed through a %zu-byte Boost.Serialization buffer\n", buffer.size());
      }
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
