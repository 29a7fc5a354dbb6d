// `thermodem branch CHECKPOINT SCHEDULE --out DIR`: continues a checkpoint's state under
// another thermal schedule (a CSV `time [s],T [K]`, or a YAML file with a `schedule:` map).
// The branch's scenario is the checkpoint's with its stages replaced by that one schedule, so
// the branch's own checkpoints resume and replay like a run's; the stepper history goes on
// from the checkpoint's (a thermal-cycle history is a checkpoint chain).
#include "cli/checkpoint_files.hpp"
#include "cli/commands.hpp"
#include "cli/run.hpp"

namespace thermodem {

void add_branch_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("branch", "continue a checkpoint's state under another thermal schedule");
  auto file = std::make_shared<std::string>();
  auto schedule = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto ck = std::make_shared<CheckpointOptions>();
  cmd->add_option("checkpoint", *file, "checkpoint file, or a run folder: its newest complete checkpoint")->required();
  cmd->add_option("schedule", *schedule, "schedule: CSV (time [s],T [K]) or YAML with a schedule: map")->required();
  cmd->add_option("--out", *out, "output folder")->required();
  cmd->add_option("--threads", *threads, "OpenMP threads (default: the checkpoint's setting)");
  add_checkpoint_options(*cmd, *ck);
  cmd->callback([&exit_code, file, schedule, out, threads, ck] {
    exit_code = guarded([&] {
      FoundCheckpoint found = find_checkpoint(*file);
      dem::Checkpoint& c = found.checkpoint;
      const dem::ScheduleStage st = dem::read_schedule_file(*schedule);
      c.scenario_text = dem::scenario_with_schedule(c.scenario_text, st, found.file);
      const dem::Scenario sc = scenario_of(c, found.file);
      c.scenario_text = sc.text;
      c.run.stage_index = 0;
      c.run.stage_time_s = st.t_begin();
      RunOptions opt;
      opt.out_dir = *out;
      opt.threads = *threads;
      opt.checkpoints = *ck;
      resume_scenario(sc, c, opt);
    });
  });
}

}  // namespace thermodem
