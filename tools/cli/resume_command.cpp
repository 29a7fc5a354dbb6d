// `thermodem resume CHECKPOINT|RUN_DIR --out DIR [--threads T]`: continues a run from a
// checkpoint (given, or the newest complete one of a run folder's run) from where it was in
// its stage, then runs the scenario's later stages; the outputs continue the run folder's (in
// place when DIR is that folder).
#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/run.hpp"

#include <cstdio>

namespace thermodem {

void add_resume_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("resume", "continue a run from a checkpoint to the end of its scenario");
  auto a = std::make_shared<ContinueArgs>();
  auto via_buffer = std::make_shared<bool>(false);
  add_continue_options(*cmd, *a);
  cmd->add_flag("--via-buffer", *via_buffer,
                "pass the state through a Boost.Serialization buffer (the FMU's state encoding) before "
                "resuming: a check that both encodings carry the same state");
  cmd->callback([&exit_code, a, via_buffer] {
    exit_code = guarded([&] {
      const RunOptions opt = a->run_options();  // a bad option refused before any reading
      FoundCheckpoint found = find_checkpoint(a->checkpoint);
      if (*via_buffer) {
        const std::vector<std::byte> buffer = dem::serialize_checkpoint(found.checkpoint);
        found.checkpoint = dem::deserialize_checkpoint(buffer.data(), buffer.size());
        std::printf("state passed through a %zu-byte Boost.Serialization buffer\n", buffer.size());
      }
      if (found.file != a->checkpoint) std::printf("resuming from %s\n", found.file.c_str());
      resume_scenario(scenario_of(found.checkpoint, found.file), found.checkpoint, found.file, opt);
    });
  });
}

}  // namespace thermodem
