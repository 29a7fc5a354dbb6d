#include "thermodem/setup/scenario_setup.hpp"

#include "thermodem/checkpoints/sample_file.hpp"

namespace dem {

EngineSettings engine_settings(const Scenario& sc, int threads) {
  EngineSettings s;
  s.integrator.scheme = sc.integrator.scheme;
  s.integrator.phi = sc.integrator.phi;
  s.integrator.local_damping = sc.integrator.local_damping;
  s.integrator.time_step_s = sc.integrator.time_step_s.value_or(0.0);
  s.safety_factor_k = sc.integrator.safety_factor_k;
  s.reference_temperature_K = sc.initial_temperature_K;
  s.threads = threads >= 0 ? threads : sc.threads;
  s.interface_bonds = sc.interface_bonds;
  s.failure_rule = sc.failure_rule;
  s.nonlocal_radius_m = sc.nonlocal_radius_m;
  return s;
}

std::vector<Material> materials_of(const Scenario& sc) {
  std::vector<Material> m{sc.matrix};
  if (sc.inclusion) m.push_back(*sc.inclusion);
  return m;
}

std::string origin_of(const Scenario& sc) { return sc.file.empty() ? sc.name : sc.file.string(); }

SampleGeometry make_sample(const Scenario& sc, SampleStats& stats, std::optional<InclusionReport>* inclusions,
                           const BuildProgress& progress, std::optional<NotchReport>* notch, int threads) {
  SampleGeometry g;
  if (sc.sample.load) {
    g = read_sample(*sc.sample.load);
    stats = compute_stats(g);
  } else {
    g = build_sample(*sc.sample.build, &stats, [&](const std::string& phase, double fraction) {
      if (progress) progress(phase, fraction);
    }, threads >= 0 ? threads : sc.threads);
  }
  if (inclusions) inclusions->reset();
  if (sc.sample.inclusions) {
    try {
      InclusionReport report = add_inclusions(g, *sc.sample.inclusions);
      if (inclusions) *inclusions = std::move(report);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(origin_of(sc) + ": sample.inclusions: " + e.what());
    }
  }
  if (notch) notch->reset();
  if (sc.sample.notch) {
    try {
      const NotchReport report = cut_notch(g, *sc.sample.notch);
      stats.bonds = g.bonds.size();
      stats.coordination = g.size() ? 2.0 * static_cast<double>(g.bonds.size()) / static_cast<double>(g.size()) : 0.0;
      if (notch) *notch = report;
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(origin_of(sc) + ": sample.notch." + e.what());
    }
  }
  return g;
}

}  // namespace dem
