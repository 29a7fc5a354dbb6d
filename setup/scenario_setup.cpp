#include "thermodem/setup/scenario_setup.hpp"

#include "thermodem/checkpoints/sample_file.hpp"

namespace dem {

std::string origin_of(const Scenario& sc) { return sc.file.empty() ? sc.name : sc.file.string(); }

SampleGeometry make_sample(const Scenario& sc, SampleStats& stats, std::optional<InclusionReport>* inclusions,
                           const BuildProgress& progress, std::optional<NotchReport>* notch, int threads,
                           SampleCache* cache) {
  SampleGeometry g;
  if (sc.sample.load) {
    g = read_sample(*sc.sample.load);
    stats = compute_stats(g);
  } else {
    const BuildProgress report = [&](const std::string& phase, double fraction) {
      if (progress) progress(phase, fraction);
    };
    const int team = threads >= 0 ? threads : sc.threads;
    g = cache && !cache->dir.empty() ? cached_build(*sc.sample.build, *cache, stats, report, team)
                                     : build_sample(*sc.sample.build, &stats, report, team);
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
