// `thermodem inspect CHECKPOINT`: a summary of a checkpoint file.
#include "cli/commands.hpp"
#include "cli/run.hpp"
#include "checkpoints/checkpoint.hpp"

#include <cstdio>

namespace thermodem {

void add_inspect_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("inspect", "summarise a checkpoint file");
  auto file = std::make_shared<std::string>();
  cmd->add_option("checkpoint", *file, "checkpoint file")->required();
  cmd->callback([&exit_code, file] {
    exit_code = guarded([&] {
      const dem::Checkpoint c = dem::read_checkpoint(*file);
      std::size_t broken = 0;
      for (auto b : c.engine.bonds.broken) broken += b != 0;
      std::printf("checkpoint:      %s\n", file->c_str());
      std::printf("scenario:        %s\n", c.scenario_name.c_str());
      std::printf("elements:        %zu\n", c.engine.elements.size());
      std::printf("bonds:           %zu\n", c.engine.bonds.size());
      std::printf("broken:          %zu\n", broken);
      std::printf("temperature:     %.17g K\n", c.engine.temperature_K);
      std::printf("iteration:       %llu\n", static_cast<unsigned long long>(c.engine.iteration));
      std::size_t stages = 0;  // of its scenario, when the text parses here
      try {
        stages = scenario_of(c, *file).stages.size();
      } catch (const std::exception&) {
      }
      std::printf("stage:           %llu, %s", static_cast<unsigned long long>(c.run.stage_index),
                  c.stage.kind != dem::StageKind::none ? dem::stage_kind_name(c.stage.kind)
                  : stages > 0 && c.run.stage_index >= stages ? "after the last: the run is over"
                                                              : "not started (the stage starts afresh)");
      if (c.stage.kind != dem::StageKind::none)
        std::printf(" at step %llu (from iteration %llu)", static_cast<unsigned long long>(c.stage.step),
                    static_cast<unsigned long long>(c.stage.first_iteration));
      if (c.stage.kind == dem::StageKind::schedule) std::printf(", master time %.17g s", c.stage.master_time_s);
      std::printf("\n");
      std::printf("stepper:         master time %.17g s\n", c.stepper.master_time_s);
      std::printf("history:         %llu records (checksum %016llx; the records are in the run's history.csv)\n",
                  static_cast<unsigned long long>(c.stepper.history.records),
                  static_cast<unsigned long long>(c.stepper.history.checksum));
      std::printf("outputs:         timeseries.csv %llu bytes, history.csv %llu bytes\n",
                  static_cast<unsigned long long>(c.run.timeseries.bytes),
                  static_cast<unsigned long long>(c.run.history.bytes));
      std::printf("run:             %s\n", c.meta.run_id.empty() ? "(no id)" : c.meta.run_id.c_str());
      std::printf("format version:  %u\n", static_cast<unsigned>(c.format_version));
      std::printf("code version:    %s\n", c.code_version.c_str());
      std::printf("written:         %s on %s, %.3f s into the run\n", c.meta.created_utc.c_str(), c.meta.host.c_str(),
                  c.meta.wall_seconds);
    });
  });
}

}  // namespace thermodem
