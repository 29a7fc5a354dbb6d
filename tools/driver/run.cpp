#include "driver/run.hpp"

#include "driver/atomic_file.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/history_log.hpp"
#include "driver/host_time.hpp"
#include "driver/progress.hpp"
#include "driver/run_folder.hpp"
#include "driver/run_checkpointer.hpp"
#include "driver/run_guards.hpp"
#include "driver/stage_records.hpp"
#include "driver/run_report.hpp"
#include "driver/run_start.hpp"
#include "driver/run_stream.hpp"
#include "driver/snapshots.hpp"
#include "driver/timeseries.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/static/sequential_cooling.hpp"
#include "thermodem/static/static_stages.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <unistd.h>

namespace thermodem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using dem::origin_of;
using Clock = RunClock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The time-series row and the progress line after an iteration of a virtual-test stage whose
// fraction done is now `fraction`.
void observe(Run& run, const dem::Engine& engine, const char* part, double fraction, bool static_step = false) {
  if (static_step) run.ts.write(engine, part);  // a static equilibrium: a row each
  else run.ts.observe(engine, part);
  const dem::BoxProbe& p = run.ts.last_probe();
  char status[160];
  std::snprintf(status, sizeof status, "eps_xx = %.3e  sigma_xx = %.3e Pa", run.ts.stage_strain().x(), p.stress.x());
  run.progress.update({part, engine.iteration(), fraction, engine.temperature(), engine.broken_bonds(), status});
}

// Whether a stage's work is explicit iterations, so that its pace in iterations per second
// times another explicit stage's (a relaxation, an explicit dilatometry or tensile test; not
// a thermal stage, whose iterations are the few between its static equilibria, nor a static
// or schedule stage).
bool explicit_iterations(const dem::Stage& st) {
  if (const auto* d = std::get_if<dem::DilatometryStage>(&st)) return d->solver == dem::StageSolver::explicit_dynamics;
  if (const auto* t = std::get_if<dem::TensileStage>(&st)) return t->solver == dem::StageSolver::explicit_dynamics;
  return std::holds_alternative<dem::RelaxStage>(st);
}

// The explicit iterations the stages after k will take, estimated for the run's time left at
// stage k's pace (a dilatometry's ramp to within one increment, a tensile test from the current
// box length up to max_strain); Progress::kUnknown when stage k or a later one is not explicit
// iterations: their time does not follow from an iteration count and stage k's pace. The last
// stage: 0, the run's time left is the stage's.
double later_iterations(const dem::Scenario& sc, std::size_t k, const dem::Engine& engine) {
  if (k + 1 < sc.stages.size() && !explicit_iterations(sc.stages[k])) return Progress::kUnknown;
  double n = 0;
  for (std::size_t j = k + 1; j < sc.stages.size(); ++j) {
    const dem::Stage& st = sc.stages[j];
    if (!explicit_iterations(st)) return Progress::kUnknown;
    if (const auto* d = std::get_if<dem::DilatometryStage>(&st))
      n += std::ceil(std::fabs(d->delta_T_K) / d->dT_per_iteration_K) + static_cast<double>(d->relax_iterations);
    else if (const auto* t = std::get_if<dem::TensileStage>(&st))
      n += t->max_strain * dem::probe_box(engine).length.x() / (2.0 * t->displacement_per_iteration_m) +
           static_cast<double>(t->hold_iterations);
    else
      n += static_cast<double>(std::get<dem::RelaxStage>(st).iterations);
  }
  return n;
}

// A virtual-test runner R (dilatometry, tensile, relax) to its end: a row and a checkpoint
// when due after every iteration.
// A step that left the iteration count (a static runner's equilibrium) writes a row.
template <class R>
void run_steps(Run& run, Checkpointer& ck, std::size_t k, dem::Engine& engine, R& runner) {
  while (!runner.done()) {
    const std::uint64_t before = engine.iteration();
    const char* part = runner.step();
    run.guards.after_iteration(engine);
    observe(run, engine, part, runner.fraction(), engine.iteration() == before);
    ck.after_step(k, engine, nullptr, runner.state(), runner.done());
  }
}

// A thermal stage to its end: a row, the progress line and a checkpoint when due after every
// thermal step. Its static mechanics: a solver set up again whenever bonds broke, so that it is
// always the one of the engine's broken flags (a resumed stage sets up the solver the
// uninterrupted one has). A solver kept across breaks (its K0 a step or more stale; tangent_cg
// still converges on the engine's forces) took 2.3 times the CG iterations at 10,000 elements,
// more than the set-ups it saved (docs/thermal.md, "Cost").
json run_thermal(Run& run, Checkpointer& ck, std::size_t k, dem::Engine& engine, const dem::ThermalStage& th,
                 const dem::StageState* resume) {
  std::unique_ptr<dem::StaticSolver> solver;
  std::size_t solved_broken = 0;
  const dem::Equilibrate equilibrate = [&](dem::Engine& e) {
    if (!solver || e.broken_bonds() != solved_broken)
      solver = std::make_unique<dem::StaticSolver>(e, dem::default_linear_method());
    solved_broken = e.broken_bonds();
    solver->equilibrate(e);
  };
  dem::ThermalRun r(engine, th, resume, equilibrate);
  while (!r.done()) {
    r.step();
    run.guards.check(engine);
    run.ts.set_thermal_time(r.time());
    run.ts.write(engine, "thermal");
    const std::vector<double>& T = engine.temperature_field();
    char status[160];
    std::snprintf(status, sizeof status, "t = %.4g s  T in [%.1f, %.1f] K", r.time(),
                  *std::min_element(T.begin(), T.end()), *std::max_element(T.begin(), T.end()));
    run.progress.update({"thermal", engine.iteration(), r.fraction(), engine.temperature(), engine.broken_bonds(), status});
    ck.after_step(k, engine, nullptr, r.state(), r.done());
  }
  run.ts.set_thermal_time(std::numeric_limits<double>::quiet_NaN());
  run.guards.stage_end(engine);
  const dem::ThermalResult res = r.finish();
  json j = {{"type", "thermal"},           {"duration_s", res.duration_s},
            {"time_step_s", res.time_step_s}, {"steps", res.steps},
            {"iterations", res.iterations}, {"broken_bonds", res.broken_bonds},
            {"T_start_K", res.T_start_K},   {"T_end_K", res.T_end_K},
            {"T_min_K", res.T_min_K},       {"T_max_K", res.T_max_K},
            {"volume_m3", res.volume_m3},   {"outer_face_area_m2", res.outer_face_area_m2},
            {"heat_capacity_J_per_K", res.heat_capacity_J_per_K}};
  if (res.first_break_time_s >= 0) j["first_break_time_s"] = res.first_break_time_s;
  return j;
}

// Stage k of the scenario on `engine`, afresh or continued from `resume` (its StageState). A
// schedule stage continues run.stepper when resumed, and when it is the first stage and a
// chain is carried in (a branch's schedule: its history goes on from the run it branched
// from); otherwise it starts a stepper of its own (strains from its start).
json run_stage(Run& run, Checkpointer& ck, std::size_t k, std::unique_ptr<dem::Engine>& engine,
               const dem::StageState* resume) {
  const dem::Stage& stage = run.sc.stages[k];
  const dem::StageKind kind = kind_of(stage);
  const char* name = dem::stage_kind_name(kind);
  run.progress.stage(k, run.sc.stages.size(), name, later_iterations(run.sc, k, *engine));
  run.guards.stage(k, name, *engine);
  if (resume) {
    run.ts.resume_stage(name, resume->length_start, resume->T_start_K);
    ck.stage_resumed(resume->master_time_s);
  } else {
    const auto* sch = std::get_if<dem::ScheduleStage>(&stage);
    ck.stage_start(k, *engine, sch ? sch->t_begin() : 0.0);
    run.ts.begin_stage(*engine, name);
  }
  json j;
  const auto dilatometry = [&](auto& r, const dem::DilatometryStage& d) {
    run_steps(run, ck, k, *engine, r);
    run.guards.check(*engine);
    const dem::DilatometryResult result = r.result();
    run.guards.dilatometry_end(*engine, d, result);
    run.guards.stage_end(*engine, nullptr, &result);
    return dilatometry_json(result, d);
  };
  const auto tensile = [&](auto& r, const dem::TensileStage& t) {
    run_steps(run, ck, k, *engine, r);
    run.guards.check(*engine);
    const dem::TensileResult result = r.finish();
    run.guards.stage_end(*engine, &result);
    return tensile_json(result, t);
  };
  if (const auto* d = std::get_if<dem::DilatometryStage>(&stage)) {
    if (d->solver == dem::StageSolver::static_equilibrium) {
      dem::StaticDilatometryRun r(*engine, *d, resume);
      j = dilatometry(r, *d);
      j["solver"] = "static";
      if (r.first_break_prediction() > 0) run.static_first_break_K = r.first_break_prediction();
    } else if (d->solver == dem::StageSolver::sequential) {
      dem::SequentialDilatometryRun r(*engine, *d, resume);
      j = dilatometry(r, *d);
      j["solver"] = "sequential";
    } else {
      dem::DilatometryRun r(*engine, *d, resume);
      j = dilatometry(r, *d);
    }
  } else if (const auto* t = std::get_if<dem::TensileStage>(&stage)) {
    if (t->solver == dem::StageSolver::static_equilibrium) {
      dem::StaticTensileRun r(*engine, *t, resume);
      j = tensile(r, *t);
      j["solver"] = "static";
    } else {
      dem::TensileRun r(*engine, *t, resume);
      j = tensile(r, *t);
    }
  } else if (const auto* th = std::get_if<dem::ThermalStage>(&stage)) {
    j = run_thermal(run, ck, k, *engine, *th, resume);
  } else if (const auto* rs = std::get_if<dem::RelaxStage>(&stage)) {
    dem::RelaxRun r(*engine, *rs, resume);
    run_steps(run, ck, k, *engine, r);
    run.guards.check(*engine);
    run.guards.stage_end(*engine);
    j = {{"type", "relax"}, {"iterations", rs->iterations}};
  } else {
    const auto& st = std::get<dem::ScheduleStage>(stage);
    dem::StepperSettings settings = st.stepper;
    std::unique_ptr<dem::Stepper> stepper;
    if (resume || (k == 0 && run.stepper.history.records > 0)) {  // the stage's settings, the state's boundary mode
      dem::StepperState state = run.stepper;
      settings.boundary = state.settings.boundary;
      state.settings = settings;
      stepper = std::make_unique<dem::Stepper>(std::move(*engine), std::move(state));
    } else {
      stepper = std::make_unique<dem::Stepper>(std::move(*engine), settings);
    }
    engine.reset();
    dem::ScheduleRun r(*stepper, st, resume);
    while (!r.done()) {
      r.step();
      run.guards.check(stepper->engine());
      run.guards.after_advance(*stepper);
      run.ts.write(stepper->engine(), name);
      run.history.add(k, stepper->last_record());
      const dem::StepperOutputs o = stepper->outputs();
      char status[160];
      std::snprintf(status, sizeof status, "t = %.1f s  eps_xx = %.3e", r.state().master_time_s, o.eps[0]);
      run.progress.update({name, o.iteration, r.fraction(), o.T_K, o.broken_bonds, status});
      ck.after_step(k, stepper->engine(), &stepper->state(), r.state(), r.done());
    }
    run.guards.stage_end(stepper->engine());
    j = schedule_json(r.result());
    run.stepper = stepper->state();
    engine = std::make_unique<dem::Engine>(std::move(stepper->engine()));
  }
  j["crack_area_density_per_m"] = engine->crack_area_density();  // the sample's, at the stage's end
  j["dissipated_crack_area_density_per_m"] = engine->dissipated_crack_area_density();
  j["softening_bonds"] = engine->softening_bonds();
  run.progress.finish();
  return j;
}

// summary.json: the sample's figures, each stage's and the end state's; returns it.
json write_summary(const Run& run, const dem::Engine& engine) {
  json summary = run.results["sample"];
  for (const json& r : run.results["stages"]) summarise_stage(r, summary);
  const std::size_t bond_count = engine.bonds().size();
  summary["broken_bonds"] = engine.broken_bonds();
  summary["crack_area_density_per_m"] = engine.crack_area_density();
  summary["dissipated_crack_area_density_per_m"] = engine.dissipated_crack_area_density();
  summary["failure_rule"] = dem::kFailureRuleNames[static_cast<int>(engine.failure_rule())];
  summary["softening_bonds"] = engine.softening_bonds();
  summary["iterations"] = engine.iteration();
  summary["time_step_s"] = engine.time_step();
  summary["critical_time_step_s"] = engine.critical().dt_s;
  summary["stages"] = run.results["stages"];
  summary["damage"] = bond_count ? static_cast<double>(engine.broken_bonds()) / static_cast<double>(bond_count) : 0.0;
  summary["warnings"] = run.results.value("warnings", json::array());  // the guards' (run_guards.hpp)
  write_file_atomically(run.opt.out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

// timings.json: what differs between two runs of the same physics (wall times, host, threads,
// the checkpoint resumed or branched from, outputs that start at it).
void write_timings(const Run& run, const Start& start, const dem::Engine& engine, double wall_s, double final_s,
                   const json& incomplete) {
  json timings = {{"run_id", start.run_id}, {"command", start.command}, {"host", host_name()},
                  {"finished_utc", utc_now()}, {"threads", engine.threads()}, {"wall_s", wall_s},
                  {"stages", run.timing_stages}, {"final_checkpoint_write_s", final_s}};
  if (const dem::Checkpoint* from = start.from) {
    json f = {{"checkpoint", fs::absolute(start.from_file).string()}, {"run_id", from->meta.run_id},
              {"iteration", from->engine.iteration}, {"stage", from->run.stage_index},
              {"stage_type", dem::stage_kind_name(from->stage.kind)}, {"previous_wall_s", from->meta.wall_seconds}};
    if (from->stage.kind == dem::StageKind::schedule) f["master_time_s"] = from->stage.master_time_s;
    timings[start.command == "branch" ? "branched_from" : "resumed_from"] = f;
  }
  if (!start.sample_timing.is_null()) timings["sample"] = start.sample_timing;
  if (!incomplete.empty()) timings["incomplete_outputs"] = incomplete;
  write_file_atomically(run.opt.out_dir / "timings.json", timings.dump(2) + "\n");
}

}  // namespace

// The references of a run whose stages start at T_start_K (bounds at the sample's inclusion
// fraction, Selsing's pressure for the cooling the stages do).
void set_references(const dem::Scenario& sc, double T_start_K, json& sample) {
  for (const char* k : {"E_lower_Pa", "E_upper_Pa", "alpha_lower_per_K", "alpha_upper_per_K", "selsing_pressure_Pa",
                        "selsing_cooling_K"})
    sample.erase(k);
  add_references(sc, sample.value("volume_fraction", 0.0), T_start_K, sample);
}

json run_from(const dem::Scenario& sc, RunOptions opt, Start start, Clock::time_point wall0) {
  if (opt.exact_threads) start.engine->pin_threads(opt.threads);
  if (opt.scenario_directory.empty()) {
    std::error_code ec;
    opt.scenario_directory = sc.file.empty() ? fs::current_path(ec) : fs::absolute(sc.file, ec).parent_path();
  }
  const fs::path& out = opt.out_dir;
  json record = {{"run_id", start.run_id}, {"scenario", sc.name}, {"command", start.command},
                 {"created_utc", utc_now()}, {"host", host_name()}};
  if (const auto old = read_run_record(out); old && (*old)["run_id"] == start.run_id) {  // in place
    record = *old;
    record["resumed_utc"] = utc_now();
  }
  write_run_record(out, record);
  TimeSeries ts(out / "timeseries.csv", sc.output.every_iterations, has_thermal_stage(sc));
  HistoryLog history(out / "history.csv");
  Snapshots snapshots(out, sc.output.snapshots_every_iterations);
  json incomplete = json::array();
  const dem::Checkpoint* from = start.from;
  auto restore = [&](RunStream& s, const dem::StreamPosition& p) {
    std::string why;
    if (start.source_dir.empty()) why = "the checkpoint's run folder is not known";
    if (!why.empty() || !s.restore(start.source_dir, p, why)) {
      std::fprintf(stderr, "warning: %s starts at the checkpoint, without the rows before it: %s\n",
                   s.target().filename().c_str(), why.c_str());
      incomplete.push_back(s.target().filename().string());
      return false;
    }
    return true;
  };
  if (!(start.restore_timeseries && restore(ts.stream(), from->run.timeseries))) ts.start();
  if (start.restore_history && from->run.history.bytes > 0) restore(history.stream(), from->run.history);
  if (snapshots.enabled()) {
    if (start.restore_snapshots && !start.source_dir.empty())
      snapshots.restore(start.source_dir, start.engine->iteration());
    ts.attach(snapshots);
  }

  Progress progress(opt.progress);
  Guards guards(sc, progress, std::move(start.scenario_warnings));
  Run run{sc, opt, wall0, start.run_id, start.results, json::array(), start.stepper, ts, history, progress, guards};
  guards.record_in(run.results);
  Checkpointer ck(run, start.engine->iteration());
  std::unique_ptr<dem::Engine> engine = std::move(start.engine);
  // Each stage's result lines as it ends (stdout is line-buffered: a killed run's log holds the
  // finished stages'); a resumed run's earlier stages first, from its checkpoint's record.
  if (!opt.quiet)
    for (std::size_t k = 0; k < start.stage_index && k < run.results["stages"].size(); ++k)
      print_stage_result(run.results["stages"][k], json());
  for (std::size_t k = start.stage_index; k < sc.stages.size(); ++k) {
    const auto stage_wall0 = Clock::now();
    const bool continued = k == start.stage_index && start.stage.kind != dem::StageKind::none;
    json r = run_stage(run, ck, k, engine, continued ? &start.stage : nullptr);
    run.results["stages"].push_back(r);
    const auto [written, write_s] = ck.take_counts();
    run.timing_stages.push_back({{"stage", k}, {"type", r["type"]}, {"wall_s", seconds_since(stage_wall0)},
                                 {"checkpoints", written}, {"checkpoint_write_s", write_s}});
    if (run.static_first_break_K > 0) {  // not in summary.json: a resume past the prefix has none
      run.timing_stages.back()["first_break_T_K_static"] = run.static_first_break_K;
      run.static_first_break_K = 0;
    }
    if (!opt.quiet) print_stage_result(r, run.timing_stages.back());
  }
  snapshots.maybe_write(*engine, true);  // the final state
  ck.final(*engine);
  const double final_s = ck.take_counts().second;
  ts.commit();
  history.commit();
  write_breaks(*engine, out / "breaks.csv");

  const json summary = write_summary(run, *engine);
  const double wall = seconds_since(wall0);
  write_timings(run, start, *engine, wall, final_s, incomplete);

  if (!opt.quiet) {
    print_references(summary);
    if (const std::size_t n = summary["warnings"].size())
      std::printf("%zu warning%s (above, and in summary.json \"warnings\")\n", n, n == 1 ? "" : "s");
    std::printf("%llu iterations in %.1f s; results in %s\n", static_cast<unsigned long long>(engine->iteration()),
                wall, out.string().c_str());
  }
  return summary;
}

json run_scenario(const dem::Scenario& sc, const RunOptions& opt) {
  const auto wall0 = Clock::now();
  check_checkpoint_options(sc, opt.checkpoints);
  create_run_folder(opt.out_dir, opt.names);
  const RunFolderLock lock(opt.out_dir);
  claim_run_folder(opt.out_dir, opt.force, {}, opt.names);
  remove_dead_temporaries(opt.out_dir);
  dem::SampleCache cache;
  cache.dir = opt.sample_cache;
  const auto setup0 = Clock::now();
  dem::ScenarioEngine built = obtain_engine(sc, opt.threads, &cache);
  const dem::SampleStats& stats = built.stats;
  const json sample_timing = sample_source(sc, cache, stats, seconds_since(setup0), opt.quiet);
  const std::optional<dem::InclusionReport>& inclusions = built.inclusions;
  const std::optional<dem::NotchReport>& notch = built.notch;
  Start start;
  start.engine = std::make_unique<dem::Engine>(std::move(built.engine));
  start.scenario_warnings = std::move(built.warnings);
  const dem::Engine& engine = *start.engine;
  if (!opt.quiet)
    std::printf("%s: %zu elements, %zu bonds, coordination %.3f, solid fraction %.4f, dt = %.4g s (critical %.4g s, %s)\n",
                sc.name.c_str(), stats.elements, stats.bonds, stats.coordination, stats.solid_fraction,
                engine.time_step(), engine.critical().dt_s, engine.critical().governing.c_str());
  if (!opt.quiet && inclusions)
    std::printf("inclusions: %zu, volume fraction %.4f (target %.4f, elements %.4f), %zu inclusion elements, %.1f per inclusion\n",
                inclusions->inclusions.size(), inclusions->geometric_fraction, inclusions->target_fraction,
                inclusions->element_fraction, inclusions->inclusion_elements, inclusions->elements_per_inclusion);
  if (!opt.quiet && notch)
    std::printf("notch: %zu bonds cut, precut crack area density %.6g 1/m\n", notch->cut_bonds,
                notch->area_density_per_m());
  start.results = {{"sample", sample_json(sc, engine, stats, inclusions, notch)}, {"stages", json::array()}};
  set_references(sc, sc.initial_temperature_K, start.results["sample"]);
  start.sample_timing = sample_timing;
  start.run_id = new_run_id();
  start.command = "run";
  return run_from(sc, opt, std::move(start), wall0);
}

}  // namespace thermodem
