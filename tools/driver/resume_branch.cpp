// `thermodem resume` and `branch`: a run continued from a checkpoint, in its folder or
// another, or a new run starting from one (run_start.hpp).
#include "driver/checkpoint_files.hpp"
#include "driver/continued_outputs.hpp"
#include "driver/run.hpp"
#include "driver/run_folder.hpp"
#include "driver/run_start.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"

#include <algorithm>
#include <cstdio>

namespace thermodem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The run folder a checkpoint file belongs to: DIR for DIR/checkpoints/<name>.h5, else its
// /meta/run_directory when that folder holds the same run; empty when not known.
fs::path run_folder_of(const dem::Checkpoint& c, const fs::path& file) {
  std::error_code ec;
  const fs::path parent = fs::absolute(file, ec).parent_path();
  if (parent.filename() == "checkpoints" && fs::is_directory(parent.parent_path(), ec)) return parent.parent_path();
  const fs::path dir = c.meta.run_directory;
  if (!dir.empty() && fs::is_directory(dir, ec))
    if (const auto record = read_run_record(dir); record && (*record)["run_id"] == c.meta.run_id) return dir;
  return {};
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return !a.empty() && !b.empty() && fs::equivalent(a, b, ec);
}

}  // namespace

dem::Scenario scenario_of(const dem::Checkpoint& c, const std::filesystem::path& file) {
  const std::filesystem::path base =
      c.meta.scenario_directory.empty() ? file.parent_path() : std::filesystem::path(c.meta.scenario_directory);
  return dem::parse_scenario(c.scenario_text, file.string(), base);
}

bool same_physics(dem::Checkpoint a, dem::Checkpoint b) {
  a.meta = {};
  b.meta = {};
  a.engine.settings.threads = b.engine.settings.threads = 0;
  return dem::serialize_checkpoint(a) == dem::serialize_checkpoint(b);
}

namespace {

// The run record of a checkpoint: its JSON, or a CheckpointError naming the file.
json results_of(const dem::Checkpoint& c, const fs::path& file) {
  try {
    json j = json::parse(c.run.results);
    if (j.is_object() && j.contains("sample") && j["sample"].is_object() && j.contains("stages") &&
        j["stages"].is_array())
      return j;
  } catch (const json::exception&) {
  }
  throw dem::CheckpointError(file.string() + ": /run/results is not the record of a run (a JSON object with "
                             "\"sample\" and \"stages\")");
}

// Prepares out_dir for a run continuing checkpoint `c` (in place, or elsewhere).
void claim_for(const dem::Checkpoint& c, const fs::path& source, const RunOptions& opt, bool in_place) {
  if (!in_place) {
    claim_run_folder(opt.out_dir, opt.force);
  } else {
    const auto record = read_run_record(opt.out_dir);
    if (record && (*record)["run_id"] != c.meta.run_id)
      throw std::invalid_argument(opt.out_dir.string() + " holds run " + (*record)["run_id"].get<std::string>() +
                                  ", not the checkpoint's run " + c.meta.run_id);
    // Back to where the checkpoint was: the end of the run and the checkpoints past it go (a
    // resume writes them again, the same).
    std::error_code ec;
    for (const char* f : {"summary.json", "timings.json", "breaks.csv", "timeseries.h5", "history.h5"})
      fs::remove(opt.out_dir / f, ec);
    fs::remove(opt.out_dir / "checkpoints" / "final.h5", ec);
    for (const auto& [iteration, file] : numbered_checkpoints(opt.out_dir / "checkpoints"))
      if (iteration > c.engine.iteration) fs::remove(file, ec);
  }
  remove_dead_temporaries(opt.out_dir);
  // The killed run's temporary files (its pid is gone); a replay (no outputs restored) reads only.
  if (!source.empty() && !in_place && opt.restore_outputs) remove_dead_temporaries(source);
}

// Before anything is written: std::invalid_argument (exit 2) when the outputs in `source` that
// the run would continue are another version's (foreign_outputs).
void refuse_foreign_outputs(const fs::path& source, const dem::Scenario& sc, bool timeseries, bool history) {
  const std::string why = foreign_outputs(source, sc, timeseries, history);
  if (!why.empty())
    throw std::invalid_argument(why + "; nothing was changed. Continue it with the version of thermodem that "
                                "started it, or run its scenario again from scratch (thermodem run SCENARIO --out " +
                                source.string() + " --force)");
}

}  // namespace

json resume_scenario(const dem::Scenario& sc, const dem::Checkpoint& c, const fs::path& file, const RunOptions& opt_in) {
  const auto wall0 = Clock::now();
  RunOptions opt = opt_in;
  if (opt.scenario_directory.empty()) opt.scenario_directory = c.meta.scenario_directory;
  check_checkpoint_options(sc, opt.checkpoints);
  const std::size_t n = sc.stages.size();
  if (c.run.stage_index > n || (c.run.stage_index == n && c.stage.kind != dem::StageKind::none))
    throw dem::CheckpointError(file.string() + ": /run/stage_index " + std::to_string(c.run.stage_index) +
                               " is not a stage of its scenario (" + std::to_string(n) + " stages)");
  if (c.stage.kind != dem::StageKind::none && c.stage.kind != kind_of(sc.stages[c.run.stage_index]))
    throw dem::CheckpointError(file.string() + ": /stage/kind is " + dem::stage_kind_name(c.stage.kind) +
                               " but stage " + std::to_string(c.run.stage_index) + " of its scenario is a " +
                               dem::stage_kind_name(kind_of(sc.stages[c.run.stage_index])) + " stage");
  const fs::path source = run_folder_of(c, file);
  if (opt.restore_outputs && !source.empty())
    refuse_foreign_outputs(source, sc, true, c.run.history.bytes > 0);
  create_run_folder(opt.out_dir);
  const bool in_place = same_folder(source, opt.out_dir);
  const RunFolderLock lock(opt.out_dir);
  claim_for(c, source, opt, in_place);

  Start start;
  start.engine = std::make_unique<dem::Engine>(c.engine, opt.threads > 0 ? opt.threads : 0);
  start.stage_index = c.run.stage_index;
  start.stage = c.stage;
  start.stepper = c.stepper;
  start.results = results_of(c, file);
  start.run_id = c.meta.run_id.empty() ? new_run_id() : c.meta.run_id;
  start.command = "resume";
  start.from = &c;
  start.from_file = file;
  start.source_dir = source;
  start.restore_timeseries = start.restore_history = start.restore_snapshots = opt.restore_outputs;
  start.scenario_warnings = dem::calibration_warnings(sc);
  if (!opt.quiet) {
    std::printf("%s: resumed from %s (run %s), iteration %llu, ", sc.name.c_str(), file.string().c_str(),
                start.run_id.c_str(), static_cast<unsigned long long>(c.engine.iteration));
    if (c.run.stage_index == n) std::printf("after the last stage");
    else if (c.stage.kind == dem::StageKind::none) std::printf("at the start of stage %llu (%s)", static_cast<unsigned long long>(c.run.stage_index), dem::stage_kind_name(kind_of(sc.stages[c.run.stage_index])));
    else std::printf("stage %llu (%s) at step %llu", static_cast<unsigned long long>(c.run.stage_index),
                     dem::stage_kind_name(c.stage.kind), static_cast<unsigned long long>(c.stage.step));
    if (c.stage.kind == dem::StageKind::schedule) std::printf(", master time %.6g s", c.stage.master_time_s);
    std::printf("; %zu elements, %zu bonds, %zu broken%s\n", start.engine->elements().size(),
                start.engine->bonds().size(), start.engine->broken_bonds(), in_place ? "; in place" : "");
  }
  return run_from(sc, opt, std::move(start), wall0);
}

json branch_scenario(const dem::Scenario& sc, const dem::Checkpoint& c, const fs::path& file, const RunOptions& opt_in) {
  const auto wall0 = Clock::now();
  RunOptions opt = opt_in;
  if (opt.scenario_directory.empty()) opt.scenario_directory = c.meta.scenario_directory;
  check_checkpoint_options(sc, opt.checkpoints);
  const fs::path source = run_folder_of(c, file);
  if (!source.empty()) refuse_foreign_outputs(source, sc, false, c.run.history.bytes > 0);
  create_run_folder(opt.out_dir);
  if (same_folder(source, opt.out_dir))
    throw std::invalid_argument("--out " + opt.out_dir.string() + " is the folder of the run branched from; a branch "
                                "is a run of its own: choose another --out");
  const RunFolderLock lock(opt.out_dir);
  claim_for(c, source, opt, false);

  Start start;
  start.engine = std::make_unique<dem::Engine>(c.engine, opt.threads > 0 ? opt.threads : 0);
  start.stepper = c.stepper;  // the chain of the last schedule stage goes on (run_stage)
  if (c.stage.kind == dem::StageKind::tensile) {  // from a test's middle: the faces freed, as its end would
    start.engine->release_constraints();
    start.engine->set_breaking(c.stage.breaking_before);
  }
  start.results = {{"sample", results_of(c, file)["sample"]}, {"stages", json::array()}};
  set_references(sc, c.engine.temperature_K, start.results["sample"]);
  start.run_id = new_run_id();
  start.command = "branch";
  start.from = &c;
  start.from_file = file;
  start.source_dir = source;
  start.restore_history = true;  // the chain's records before the branch
  start.scenario_warnings = dem::calibration_warnings(sc);
  opt.checkpoints.at_start = true;  // its start, from which `thermodem replay` re-runs it
  if (!opt.quiet) {
    const auto& st = std::get<dem::ScheduleStage>(sc.stages.front());
    double lo = st.points.front().T_K, hi = lo;
    for (const dem::SchedulePoint& p : st.points) lo = std::min(lo, p.T_K), hi = std::max(hi, p.T_K);
    const dem::Scenario parent = scenario_of(c, file);
    std::string where = c.run.stage_index >= parent.stages.size()
                            ? "at the end of the run"
                            : "stage " + std::to_string(c.run.stage_index) + " (" +
                                  dem::stage_kind_name(kind_of(parent.stages[c.run.stage_index])) + ", " +
                                  (c.stage.kind == dem::StageKind::none ? "at its start"
                                                                         : "step " + std::to_string(c.stage.step)) +
                                  ")";
    std::printf("%s: branched from %s (run %s, %s, iteration %llu", sc.name.c_str(), file.string().c_str(),
                c.meta.run_id.c_str(), where.c_str(), static_cast<unsigned long long>(c.engine.iteration));
    if (c.stage.kind == dem::StageKind::schedule) std::printf(", master time %.6g s", c.stage.master_time_s);
    // The schedule's own times, and the master times history.csv records them at: a chain
    // goes on from the stepper's master time, a new stepper starts at 0.
    const bool chain = c.stepper.history.records > 0;
    const double t0 = chain ? c.stepper.master_time_s : 0.0, shift = t0 - st.t_begin();
    std::printf(", T = %.2f K): new run %s, schedule %.6g -> %.6g s over T %.2f .. %.2f K", c.engine.temperature_K,
                start.run_id.c_str(), st.t_begin(), st.t_end(), lo, hi);
    if (shift != 0)
      std::printf(", its times shifted by %+.6g s to master time %.6g -> %.6g s (history.csv)", shift, t0,
                  t0 + (st.t_end() - st.t_begin()));
    std::printf("%s; %zu elements, %zu bonds, %zu broken\n", chain ? ", the stepper history continued" : "",
                start.engine->elements().size(), start.engine->bonds().size(), start.engine->broken_bonds());
  }
  return run_from(sc, opt, std::move(start), wall0);
}


}  // namespace thermodem
