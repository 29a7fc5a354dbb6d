// `thermodem branch CHECKPOINT SCHEDULE --out DIR`: continues a checkpoint's state under
// another thermal schedule (a CSV `time [s],T [K]`, stepped as the checkpoint's own schedule
// stage was, or a YAML file with a `schedule:` map and its own stepping keys).
// The branch's scenario is the checkpoint's with its stages replaced by that one schedule, so
// the branch's own checkpoints resume and replay like a run's; the stepper history goes on
// from the checkpoint's (a thermal-cycle history is a checkpoint chain).
#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/run.hpp"

#include <algorithm>

namespace thermodem {
namespace {

bool is_csv(const std::string& file) {
  const std::string ext = std::filesystem::path(file).extension().string();
  return ext == ".csv" || ext == ".CSV";
}

// A CSV schedule carries only the points: the branch steps as the schedule stage the
// checkpoint was written in, or the last one before it, did (master step, ramp limit,
// relaxation), so a branch of a run continues the way the run went (the defaults when no
// schedule stage ran). A YAML schedule file sets these itself.
void inherit_stepping(dem::ScheduleStage& st, const dem::Checkpoint& c, const std::filesystem::path& file) {
  const dem::Scenario sc = scenario_of(c, file);
  const dem::ScheduleStage* from = nullptr;
  const std::size_t last = std::min<std::size_t>(c.run.stage_index + 1, sc.stages.size());
  for (std::size_t k = 0; k < last; ++k)
    if (const auto* s = std::get_if<dem::ScheduleStage>(&sc.stages[k]);
        s && (k < c.run.stage_index || c.stage.kind == dem::StageKind::schedule))
      from = s;
  if (!from) return;
  st.master_step_s = from->master_step_s;
  st.stepper = from->stepper;
}

}  // namespace

void add_branch_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("branch", "continue a checkpoint's state under another thermal schedule");
  auto a = std::make_shared<ContinueArgs>();
  auto schedule = std::make_shared<std::string>();
  add_continue_options(*cmd, *a);
  cmd->add_option("schedule", *schedule, "schedule: CSV (time [s],T [K]) or YAML with a schedule: map")->required();
  cmd->callback([&exit_code, a, schedule] {
    exit_code = guarded([&] {
      const RunOptions opt = a->run_options();  // a bad option refused before any reading
      FoundCheckpoint found = find_checkpoint(a->checkpoint);
      dem::Checkpoint& c = found.checkpoint;
      dem::ScheduleStage st = dem::read_schedule_file(*schedule);
      if (is_csv(*schedule)) inherit_stepping(st, c, found.file);
      c.scenario_text = dem::scenario_with_schedule(c.scenario_text, st, found.file);
      const dem::Scenario sc = scenario_of(c, found.file);
      branch_scenario(sc, c, found.file, opt);
    });
  });
}

}  // namespace thermodem
