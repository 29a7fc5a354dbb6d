#include "cli/run.hpp"

#include "cli/atomic_file.hpp"
#include "cli/checkpoint_files.hpp"
#include "cli/progress.hpp"
#include "cli/run_report.hpp"
#include "cli/timeseries.hpp"
#include "probes/probes.hpp"
#include "checkpoints/sample_file.hpp"
#include "setup/scenario_setup.hpp"
#include "stepper/stepper.hpp"
#include "virtual_tests/virtual_tests.hpp"

#include <algorithm>
#include <chrono>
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

using nlohmann::json;

json vec3_json(const dem::Vec3& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"mean", v.mean()}};
}

using dem::engine_settings;
using dem::materials_of;
using dem::origin_of;

using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  return gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string();
}

// Writes the checkpoints of a schedule stage and prunes the numbered ones to the newest K.
class Checkpointer {
 public:
  Checkpointer(const dem::Scenario& sc, const RunOptions& opt, std::size_t stage_index, Clock::time_point wall0,
               std::uint64_t iteration, double master_time_s)
      : sc_(sc), opt_(opt), index_(stage_index), wall0_(wall0), last_write_(Clock::now()),
        dir_(opt.out_dir / "checkpoints") {
    std::filesystem::create_directories(dir_);
    remove_stale_temporaries(dir_);
    for (double at : opt.checkpoints.at_master_times_s)
      if (at > master_time_s) pending_times_.push_back(at);  // a resumed stage is past the others  // of a write this folder's previous run did not finish
    const std::uint64_t n = opt.checkpoints.every_iterations;
    if (n > 0) next_iteration_ = (iteration / n + 1) * n;
  }

  // Called after every advance: a numbered checkpoint when one is due.
  void after_advance(const dem::Stepper& st, double t) {
    const CheckpointOptions& o = opt_.checkpoints;
    const std::uint64_t it = st.engine().iteration();
    bool due = false;
    if (o.every_iterations > 0 && it >= next_iteration_) {
      due = true;
      next_iteration_ = (it / o.every_iterations + 1) * o.every_iterations;
    }
    if (o.every_seconds > 0 && std::chrono::duration<double>(Clock::now() - last_write_).count() >= o.every_seconds)
      due = true;
    if (due) numbered(st, t);
    for (double& at : pending_times_)
      if (t >= at) {
        char name[48];
        std::snprintf(name, sizeof name, "t%.10g.h5", t);
        write(st, t, dir_ / name);
        at = std::numeric_limits<double>::infinity();  // written
      }
  }

  void numbered(const dem::Stepper& st, double t) {
    write(st, t, dir_ / (std::to_string(st.engine().iteration()) + ".h5"));
    prune();
  }
  void final(const dem::Stepper& st, double t) { write(st, t, dir_ / "final.h5"); }
  std::size_t written() const { return written_; }
  double write_seconds() const { return write_seconds_; }  // wall time spent writing them

 private:
  void write(const dem::Stepper& st, double t, const std::filesystem::path& file) {
    dem::Checkpoint c;
    c.code_version = THERMODEM_VERSION;
    c.scenario_text = sc_.text;
    c.scenario_name = sc_.name;
    c.engine = st.engine().state();
    c.stepper = st.state();
    c.run.stage_index = index_;
    c.run.stage_time_s = t;
    c.meta.created_utc = utc_now();
    c.meta.host = host_name();
    std::error_code ec;
    c.meta.run_directory = std::filesystem::absolute(opt_.out_dir, ec).string();
    c.meta.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0_).count();
    c.meta.scenario_directory = opt_.scenario_directory.string();
    const auto t0 = Clock::now();
    dem::write_checkpoint(c, file);
    last_write_ = Clock::now();
    write_seconds_ += std::chrono::duration<double>(last_write_ - t0).count();
    ++written_;
  }

  // Removes the oldest numbered checkpoints beyond `keep`.
  void prune() {
    auto numbered = numbered_checkpoints(dir_);
    while (numbered.size() > std::max<std::size_t>(opt_.checkpoints.keep, 1)) {
      std::filesystem::remove(numbered.begin()->second);
      numbered.erase(numbered.begin());
    }
  }

  const dem::Scenario& sc_;
  const RunOptions& opt_;
  std::size_t index_;
  Clock::time_point wall0_, last_write_;
  std::filesystem::path dir_;
  std::uint64_t next_iteration_ = std::numeric_limits<std::uint64_t>::max();
  std::size_t written_ = 0;
  double write_seconds_ = 0;
  std::vector<double> pending_times_;  // of --checkpoint-at, +inf once written
};

// history.csv: the stepper's recorded outputs of every schedule stage run, in full precision.
class HistoryCsv {
 public:
  explicit HistoryCsv(const std::filesystem::path& file) : file_(file) {
    file_.stream() << std::setprecision(17)
                   << "stage,master_dt [s],input_T [K],master time [s],iteration,T [K],sigma_xx [Pa],"
                      "sigma_yy [Pa],sigma_zz [Pa],eps_xx [1],eps_yy [1],eps_zz [1],broken_bonds [1],bonds [1]\n";
  }
  void add(std::size_t stage, const dem::StepperState& s) {
    used_ = true;
    for (const dem::HistoryRecord& r : s.history) {
      const dem::StepperOutputs& o = r.outputs;
      file_.stream() << stage << ',' << r.master_dt_s << ',' << r.input_T_K << ',' << o.master_time_s << ','
                     << o.iteration << ',' << o.T_K << ',' << o.sigma_Pa[0] << ',' << o.sigma_Pa[1] << ','
                     << o.sigma_Pa[2] << ',' << o.eps[0] << ',' << o.eps[1] << ',' << o.eps[2] << ','
                     << o.broken_bonds << ',' << o.bonds << '\n';
    }
  }
  void commit() {
    if (used_) file_.commit();
  }

 private:
  AtomicFile file_;
  bool used_ = false;
};

// A schedule stage through a Stepper wrapping the engine (moved in and back). `from` (a
// checkpoint of this stage) gives the stepper state and the master time to continue from.
json run_schedule(std::unique_ptr<dem::Engine>& engine, const dem::ScheduleStage& st, std::size_t index,
                  const dem::Checkpoint* from, const dem::Scenario& sc, const RunOptions& opt,
                  Clock::time_point wall0, TimeSeries& ts, Progress& progress, HistoryCsv& history) {
  dem::StepperSettings settings = st.stepper;
  std::unique_ptr<dem::Stepper> stepper;
  double t = st.t_begin();
  if (from) {
    dem::StepperState state = from->stepper;
    settings.boundary = state.settings.boundary;
    state.settings = settings;
    stepper = std::make_unique<dem::Stepper>(std::move(*engine), std::move(state));
    t = from->run.stage_time_s;
  } else {
    stepper = std::make_unique<dem::Stepper>(std::move(*engine), settings);
  }
  engine.reset();
  const double T_start = stepper->engine().temperature();
  const std::uint64_t it_start = stepper->engine().iteration();
  const std::size_t broken_start = stepper->engine().broken_bonds();
  const std::size_t records_start = stepper->state().history.size();

  const auto stage_wall0 = Clock::now();
  Checkpointer ck(sc, opt, index, wall0, it_start, t);
  ts.begin_stage(stepper->engine(), "schedule");
  if (opt.checkpoints.enabled() && (!from || t == st.t_begin())) ck.numbered(*stepper, t);
  while (t < st.t_end()) {
    const double next = st.next_time(t);
    stepper->set_temperature(st.temperature_at(next));
    stepper->advance(next - t);
    t = next;
    ts.write(stepper->engine(), "schedule");
    const dem::StepperOutputs o = stepper->outputs();
    char status[160];
    std::snprintf(status, sizeof status, "t = %.1f s  T = %.2f K  eps_xx = %.3e  broken %llu", t, o.T_K, o.eps[0],
                  static_cast<unsigned long long>(o.broken_bonds));
    progress.update("schedule", o.iteration, status);
    ck.after_advance(*stepper, t);
  }
  ck.final(*stepper, t);
  progress.finish();
  const double stage_seconds = std::chrono::duration<double>(Clock::now() - stage_wall0).count();
  history.add(index, stepper->state());

  const dem::StepperOutputs o = stepper->outputs();
  json j = {{"type", "schedule"},
            {"T_start_K", T_start},
            {"T_end_K", o.T_K},
            {"master_time_s", t},
            {"advances", stepper->state().history.size() - records_start},
            {"iterations", o.iteration - it_start},
            {"broken_bonds", o.broken_bonds - broken_start},
            {"strain_end", {{"x", o.eps[0]}, {"y", o.eps[1]}, {"z", o.eps[2]}}},
            {"checkpoints", ck.written()},
            {"checkpoint_write_s", ck.write_seconds()},
            {"wall_s", stage_seconds}};
  if (from) j["resumed_at_s"] = from->run.stage_time_s;
  engine = std::make_unique<dem::Engine>(std::move(stepper->engine()));
  return j;
}

// Runs one stage with the time-series writer and the progress line as observers.
json run_stage(dem::Engine& engine, const dem::Stage& stage, TimeSeries& ts, Progress& progress) {
  auto observe = [&](const char* name) {
    ts.observe(engine, name);
    const dem::BoxProbe& p = ts.last_probe();
    char status[160];
    std::snprintf(status, sizeof status, "T = %.2f K  eps_xx = %.3e  sigma_xx = %.3e Pa",
                  engine.temperature(), ts.stage_strain().x(), p.stress.x());
    progress.update(name, engine.iteration(), status);
  };
  json j;
  if (const auto* d = std::get_if<dem::DilatometryStage>(&stage)) {
    ts.begin_stage(engine, "dilatometry");
    const dem::DilatometryResult r = dem::run_dilatometry(engine, *d, observe);
    j = {{"type", "dilatometry"},   {"T_start_K", r.T_start_K},
         {"T_end_K", r.T_end_K},    {"alpha_M_per_K", vec3_json(r.alpha_M)},
         {"L_start_m", vec3_json(r.length_start)}, {"L_end_m", vec3_json(r.length_end)},
         {"residual_force_ratio", r.residual_force_ratio}, {"iterations", r.iterations},
         {"broken_bonds", r.broken_end - r.broken_start},
         {"hydrostatic_stress_Pa", {{"matrix", r.hydrostatic_matrix_Pa}, {"inclusion", r.hydrostatic_inclusion_Pa},
                                     {"inclusion_core", r.hydrostatic_inclusion_core_Pa}}}};
    if (r.broken_end > r.broken_start) j["first_break_T_K"] = r.first_break_T_K;
    json fits = json::array();
    for (const dem::AlphaFitResult& f : r.fits)
      fits.push_back({{"key", f.fit.key}, {"from_K", f.fit.from_K}, {"to_K", f.fit.to_K},
                      {"alpha_M_per_K", vec3_json(f.alpha_M)}, {"points", f.points}});
    j["fits"] = fits;
  } else if (const auto* t = std::get_if<dem::TensileStage>(&stage)) {
    ts.begin_stage(engine, "tensile");
    const dem::TensileResult r = dem::run_tensile(engine, *t, observe);
    j = {{"type", "tensile"},          {"E_M_Pa", r.E_M_Pa},
         {"E_M_fit_Pa", r.E_M_fit_Pa}, {"nu_M", r.nu_M},
         {"nu_M_y", r.nu_My},          {"nu_M_z", r.nu_Mz},
         {"strain_xx", r.strain_xx},   {"stress_xx_Pa", r.stress_xx_Pa},
         {"iterations", r.iterations}, {"frozen", t->frozen},
         {"failed", r.failed},         {"broken_bonds", r.broken_bonds}};
    if (r.failed) {
      j["sigma_f_M_Pa"] = r.sigma_f_M_Pa;
      j["strain_at_peak"] = r.strain_at_peak;
    }
  } else if (std::holds_alternative<dem::ScheduleStage>(stage)) {
    throw std::logic_error("run_stage: schedule stages run through run_schedule");
  } else {
    const auto& rs = std::get<dem::RelaxStage>(stage);
    ts.begin_stage(engine, "relax");
    dem::run_relax(engine, rs, observe);
    j = {{"type", "relax"}, {"iterations", rs.iterations}};
  }
  progress.finish();
  return j;
}

}  // namespace

nlohmann::json fabric_json(const dem::SampleFabric& f) {
  return {{"fabric_eigenvalues", f.all.eigenvalues},
          {"fabric_spread", f.all.eigenvalue_spread},
          {"fabric_deviatoric_norm", f.all.deviatoric_norm},
          {"interior_elements", f.interior_elements},
          {"interior_coordination", f.interior_coordination},
          {"interior_solid_fraction", f.interior_solid_fraction},
          {"interior_bonds", f.interior.bonds},
          {"interior_fabric_eigenvalues", f.interior.eigenvalues},
          {"interior_fabric_spread", f.interior.eigenvalue_spread},
          {"interior_fabric_deviatoric_norm", f.interior.deviatoric_norm}};
}

dem::SampleGeometry obtain_sample(const dem::Scenario& sc, dem::SampleStats& stats,
                                  std::optional<dem::InclusionReport>* inclusions) {
  if (sc.sample.load) return dem::make_sample(sc, stats, inclusions);
  Progress progress;
  dem::SampleGeometry g = dem::make_sample(sc, stats, inclusions, [&](const std::string& phase, double fraction) {
    char status[64];
    std::snprintf(status, sizeof status, "%.0f %%", 100.0 * fraction);
    progress.update("pack: " + phase, 0, status);
  });
  progress.finish();
  return g;
}

namespace {

// Stages first_stage.. of the scenario on `engine` (from: the checkpoint of stage first_stage
// to continue), then the output files and the summary. `stats` is null on resume.
json run_from(const dem::Scenario& sc, RunOptions opt, std::unique_ptr<dem::Engine> engine,
              std::size_t first_stage, const dem::Checkpoint* from, const dem::SampleStats* stats,
              const std::optional<dem::InclusionReport>& inclusions, Clock::time_point wall0);

}  // namespace

json run_scenario(const dem::Scenario& sc, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(opt.out_dir);
  dem::SampleStats stats;
  std::optional<dem::InclusionReport> inclusions;
  const dem::SampleGeometry sample = obtain_sample(sc, stats, &inclusions);

  std::unique_ptr<dem::Engine> engine;
  try {
    engine = std::make_unique<dem::Engine>(sample, materials_of(sc), engine_settings(sc, opt.threads));
  } catch (const std::invalid_argument& e) {
    throw dem::ScenarioError(origin_of(sc) + ": integrator: " + e.what());
  }
  if (!opt.quiet)
    std::printf("%s: %zu elements, %zu bonds, coordination %.3f, solid fraction %.4f, dt = %.4g s (critical %.4g s, %s)\n",
                sc.name.c_str(), stats.elements, stats.bonds, stats.coordination, stats.solid_fraction,
                engine->time_step(), engine->critical().dt_s, engine->critical().governing.c_str());
  if (!opt.quiet && inclusions)
    std::printf("inclusions: %zu, volume fraction %.4f (target %.4f, elements %.4f), %zu inclusion elements, %.1f per inclusion\n",
                inclusions->inclusions.size(), inclusions->geometric_fraction, inclusions->target_fraction,
                inclusions->element_fraction, inclusions->inclusion_elements, inclusions->elements_per_inclusion);

  return run_from(sc, opt, std::move(engine), 0, nullptr, &stats, inclusions, wall0);
}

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

json resume_scenario(const dem::Scenario& sc, const dem::Checkpoint& c, const RunOptions& opt_in) {
  const auto wall0 = Clock::now();
  RunOptions opt = opt_in;
  if (opt.scenario_directory.empty()) opt.scenario_directory = c.meta.scenario_directory;
  if (c.run.stage_index >= sc.stages.size() ||
      !std::holds_alternative<dem::ScheduleStage>(sc.stages[c.run.stage_index]))
    throw dem::CheckpointError("checkpoint: /run/stage_index " + std::to_string(c.run.stage_index) +
                               " is not a schedule stage of its scenario (" + std::to_string(sc.stages.size()) +
                               " stages)");
  std::filesystem::create_directories(opt.out_dir);
  auto engine = std::make_unique<dem::Engine>(c.engine, opt.threads > 0 ? opt.threads : 0);
  if (!opt.quiet)
    std::printf("%s: resumed at iteration %llu, stage %llu, master time %.6g s: %zu elements, %zu bonds, %zu broken\n",
                sc.name.c_str(), static_cast<unsigned long long>(engine->iteration()),
                static_cast<unsigned long long>(c.run.stage_index), c.run.stage_time_s, engine->elements().size(),
                engine->bonds().size(), engine->broken_bonds());
  return run_from(sc, opt, std::move(engine), c.run.stage_index, &c, nullptr, std::nullopt, wall0);
}

namespace {

json run_from(const dem::Scenario& sc, RunOptions opt, std::unique_ptr<dem::Engine> engine,
              std::size_t first_stage, const dem::Checkpoint* from, const dem::SampleStats* stats,
              const std::optional<dem::InclusionReport>& inclusions, Clock::time_point wall0) {
  if (opt.scenario_directory.empty()) {
    std::error_code ec;
    opt.scenario_directory = sc.file.empty() ? std::filesystem::current_path(ec)
                                             : std::filesystem::absolute(sc.file, ec).parent_path();
  }
  TimeSeries ts(opt.out_dir / "timeseries.csv", sc.output.every_iterations);
  Snapshots snapshots(opt.out_dir, sc.output.snapshots_every_iterations);
  if (snapshots.enabled()) ts.attach(snapshots);
  Progress progress;
  json stages = json::array();
  json summary;
  HistoryCsv history(opt.out_dir / "history.csv");
  for (std::size_t k = first_stage; k < sc.stages.size(); ++k) {
    const dem::Stage& stage = sc.stages[k];
    const auto* schedule = std::get_if<dem::ScheduleStage>(&stage);
    json r = schedule ? run_schedule(engine, *schedule, k, k == first_stage ? from : nullptr, sc, opt, wall0, ts,
                                     progress, history)
                      : run_stage(*engine, stage, ts, progress);
    summarise_stage(r, summary);
    stages.push_back(std::move(r));
  }
  snapshots.maybe_write(*engine, true);  // the final state
  ts.commit();
  history.commit();
  write_breaks(*engine, opt.out_dir / "breaks.csv");

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["name"] = sc.name;
  summary["seed"] = sc.seed;
  const std::size_t bond_count = engine->bonds().size();
  summary["elements"] = engine->elements().size();
  summary["bonds"] = bond_count;
  if (stats) {
    summary["coordination"] = stats->coordination;
    summary["solid_fraction"] = stats->solid_fraction;
  }
  if (from) {
    summary["resumed_from_iteration"] = from->engine.iteration;
    summary["resumed_from_stage"] = from->run.stage_index;
    summary["resumed_from_master_time_s"] = from->run.stage_time_s;
  }
  if (inclusions) {  // sample.inclusions (paper section 6)
    summary["volume_fraction"] = inclusions->geometric_fraction;
    summary["volume_fraction_target"] = inclusions->target_fraction;
    summary["volume_fraction_elements"] = inclusions->element_fraction;
    summary["inclusions"] = inclusions->inclusions.size();
    summary["elements_per_inclusion"] = inclusions->elements_per_inclusion;
    summary["inclusion_elements"] = inclusions->inclusion_elements;
  }
  add_references(sc, inclusions ? inclusions->geometric_fraction : 0.0, summary);
  if (stats) summary["fabric_eigenvalues"] = stats->fabric_eigenvalues;
  summary["broken_bonds"] = engine->broken_bonds();
  summary["iterations"] = engine->iteration();
  summary["time_step_s"] = engine->time_step();
  summary["critical_time_step_s"] = engine->critical().dt_s;
  summary["threads"] = engine->threads();
  summary["wall_s"] = wall;
  summary["stages"] = stages;
  summary["damage"] = bond_count ? static_cast<double>(engine->broken_bonds()) / static_cast<double>(bond_count) : 0.0;
  write_file_atomically(opt.out_dir / "summary.json", summary.dump(2) + "\n");

  if (!opt.quiet) {
    print_stage_results(stages);
    print_references(summary);
    std::printf("%llu iterations in %.1f s; results in %s\n",
                static_cast<unsigned long long>(engine->iteration()), wall, opt.out_dir.string().c_str());
  }
  return summary;
}

}  // namespace
}  // namespace thermodem
