#include "cli/run.hpp"

#include "cli/atomic_file.hpp"
#include "cli/progress.hpp"
#include "cli/timeseries.hpp"
#include "probes/probes.hpp"
#include "checkpoints/sample_file.hpp"
#include "virtual_tests/virtual_tests.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace thermodem {
namespace {

using nlohmann::json;

json vec3_json(const dem::Vec3& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"mean", v.mean()}};
}

dem::EngineSettings engine_settings(const dem::Scenario& sc, int threads) {
  dem::EngineSettings s;
  s.integrator.scheme = sc.integrator.scheme;
  s.integrator.phi = sc.integrator.phi;
  s.integrator.local_damping = sc.integrator.local_damping;
  s.integrator.time_step_s = sc.integrator.time_step_s.value_or(0.0);
  s.safety_factor_k = sc.integrator.safety_factor_k;
  s.reference_temperature_K = sc.initial_temperature_K;
  s.threads = threads >= 0 ? threads : sc.threads;
  return s;
}

std::vector<dem::Material> materials_of(const dem::Scenario& sc) {
  std::vector<dem::Material> m{sc.matrix};
  if (sc.inclusion) m.push_back(*sc.inclusion);
  return m;
}

std::string origin_of(const dem::Scenario& sc) {
  return sc.file.empty() ? sc.name : sc.file.string();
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
         {"hydrostatic_stress_Pa", {{"matrix", r.hydrostatic_matrix_Pa}, {"inclusion", r.hydrostatic_inclusion_Pa}}}};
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
  } else {
    const auto& rs = std::get<dem::RelaxStage>(stage);
    ts.begin_stage(engine, "relax");
    dem::run_relax(engine, rs, observe);
    j = {{"type", "relax"}, {"iterations", rs.iterations}};
  }
  progress.finish();
  return j;
}

// breaks.csv: every bond break, in the order they happened.
void write_breaks(const dem::Engine& engine, const std::filesystem::path& file) {
  AtomicFile out(file);
  out.stream() << "iteration,T [K],element,bond,x [m],y [m],z [m],hydrostatic_stress [Pa]\n";
  for (const dem::BreakEvent& b : engine.break_log())
    out.stream() << b.iteration << ',' << b.temperature_K << ',' << b.element << ',' << b.bond << ','
                 << b.position.x() << ',' << b.position.y() << ',' << b.position.z() << ','
                 << b.hydrostatic_Pa << '\n';
  out.commit();
}

}  // namespace

dem::SampleGeometry obtain_sample(const dem::Scenario& sc, dem::SampleStats& stats,
                                  std::optional<dem::InclusionReport>* inclusions) {
  dem::SampleGeometry g;
  if (sc.sample.load) {
    g = dem::read_sample(*sc.sample.load);
    stats = dem::compute_stats(g);
  } else {
    Progress progress;
    g = dem::build_sample(
        *sc.sample.build, &stats, [&](const std::string& phase, double fraction) {
          char status[64];
          std::snprintf(status, sizeof status, "%.0f %%", 100.0 * fraction);
          progress.update("pack: " + phase, 0, status);
        });
    progress.finish();
  }
  if (inclusions) inclusions->reset();
  if (sc.sample.inclusions) {
    try {
      dem::InclusionReport report = dem::add_inclusions(g, *sc.sample.inclusions);
      if (inclusions) *inclusions = std::move(report);
    } catch (const std::invalid_argument& e) {
      throw dem::ScenarioError(origin_of(sc) + ": sample.inclusions: " + e.what());
    }
  }
  return g;
}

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

  TimeSeries ts(opt.out_dir / "timeseries.csv", sc.output.every_iterations);
  Progress progress;
  json stages = json::array();
  json summary;
  for (const dem::Stage& stage : sc.stages) {
    json r = run_stage(*engine, stage, ts, progress);
    if (r["type"] == "dilatometry") {
      summary["alpha_M_per_K"] = r["alpha_M_per_K"];
      for (const json& f : r["fits"]) summary[f["key"].get<std::string>()] = f["alpha_M_per_K"];
      summary["inclusion_hydrostatic_stress_Pa"] = r["hydrostatic_stress_Pa"]["inclusion"];
      summary["matrix_hydrostatic_stress_Pa"] = r["hydrostatic_stress_Pa"]["matrix"];
    }
    if (r["type"] == "tensile") {
      summary["E_M_Pa"] = r["E_M_Pa"];
      summary["nu_M"] = r["nu_M"];
      if (r.contains("sigma_f_M_Pa")) summary["sigma_f_M_Pa"] = r["sigma_f_M_Pa"];
    }
    stages.push_back(std::move(r));
  }
  ts.commit();
  write_breaks(*engine, opt.out_dir / "breaks.csv");

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["name"] = sc.name;
  summary["seed"] = sc.seed;
  summary["elements"] = stats.elements;
  summary["bonds"] = stats.bonds;
  summary["coordination"] = stats.coordination;
  summary["solid_fraction"] = stats.solid_fraction;
  if (inclusions) {  // sample.inclusions (paper section 6)
    summary["volume_fraction"] = inclusions->geometric_fraction;
    summary["volume_fraction_target"] = inclusions->target_fraction;
    summary["volume_fraction_elements"] = inclusions->element_fraction;
    summary["inclusions"] = inclusions->inclusions.size();
    summary["elements_per_inclusion"] = inclusions->elements_per_inclusion;
    summary["inclusion_elements"] = inclusions->inclusion_elements;
  }
  summary["fabric_eigenvalues"] = stats.fabric_eigenvalues;
  summary["broken_bonds"] = engine->broken_bonds();
  summary["iterations"] = engine->iteration();
  summary["time_step_s"] = engine->time_step();
  summary["critical_time_step_s"] = engine->critical().dt_s;
  summary["threads"] = engine->threads();
  summary["wall_s"] = wall;
  summary["stages"] = stages;
  summary["damage"] = stats.bonds ? static_cast<double>(engine->broken_bonds()) / static_cast<double>(stats.bonds) : 0.0;
  write_file_atomically(opt.out_dir / "summary.json", summary.dump(2) + "\n");

  if (!opt.quiet) {
    for (const json& r : stages) {
      if (r["type"] == "dilatometry")
        std::printf("dilatometry %+.1f K: alpha_M = (%.5e, %.5e, %.5e) 1/K, residual force ratio %.2e\n",
                    r["T_end_K"].get<double>() - r["T_start_K"].get<double>(),
                    r["alpha_M_per_K"]["x"].get<double>(), r["alpha_M_per_K"]["y"].get<double>(),
                    r["alpha_M_per_K"]["z"].get<double>(), r["residual_force_ratio"].get<double>());
      if (r["type"] == "dilatometry")
        for (const json& f : r["fits"])
          std::printf("  %s: regression %.1f -> %.1f K: alpha_M = %.5e 1/K (x %.5e, y %.5e, z %.5e)\n",
                      f["key"].get<std::string>().c_str(), f["from_K"].get<double>(), f["to_K"].get<double>(),
                      f["alpha_M_per_K"]["mean"].get<double>(), f["alpha_M_per_K"]["x"].get<double>(),
                      f["alpha_M_per_K"]["y"].get<double>(), f["alpha_M_per_K"]["z"].get<double>());
      if (r["type"] == "dilatometry" && r["broken_bonds"].get<std::size_t>() > 0)
        std::printf("  %zu bonds broke, the first at T = %.2f K\n", r["broken_bonds"].get<std::size_t>(),
                    r["first_break_T_K"].get<double>());
      if (r["type"] == "tensile")
        std::printf("tensile%s to eps_xx = %.3e: E_M = %.4g GPa (fit %.4g GPa), nu_M = %.4f (y %.4f, z %.4f)\n",
                    r["frozen"].get<bool>() ? " (frozen)" : "", r["strain_xx"].get<double>(),
                    r["E_M_Pa"].get<double>() / 1e9, r["E_M_fit_Pa"].get<double>() / 1e9, r["nu_M"].get<double>(),
                    r["nu_M_y"].get<double>(), r["nu_M_z"].get<double>());
      if (r["type"] == "tensile" && r["failed"].get<bool>())
        std::printf("  failure: sigma_f_M = %.4g MPa at eps_xx = %.3e, %zu bonds broken\n",
                    r["sigma_f_M_Pa"].get<double>() / 1e6, r["strain_at_peak"].get<double>(),
                    r["broken_bonds"].get<std::size_t>());
    }
    std::printf("%llu iterations in %.1f s; results in %s\n",
                static_cast<unsigned long long>(engine->iteration()), wall, opt.out_dir.string().c_str());
  }
  return summary;
}

}  // namespace thermodem
