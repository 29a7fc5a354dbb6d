// Where a run starts (run.hpp, run_start.hpp): the scenario `thermodem run` and Python's run()
// and Stepper() run when given a file or none, its output folder, its sample or engine built
// with a progress line, its stage kinds and checkpoint options checked.
#include "driver/run_start.hpp"

#include "default_scenario.hpp"
#include "driver/progress.hpp"
#include "driver/run.hpp"
#include "thermodem/scenario/overrides.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace thermodem {

dem::Scenario scenario_to_run(const std::string& file, const std::vector<std::string>& sets) {
  return file.empty() ? dem::parse_scenario(dem::apply_overrides(kDefaultScenario, sets, kDefaultScenarioName),
                                            kDefaultScenarioName, ".", sets)
                      : dem::read_scenario(file, sets);
}

std::filesystem::path default_out_dir(const dem::Scenario& scenario) {
  return std::filesystem::path("out") / scenario.name;
}

namespace {

// The sample build's progress line ("pack: PHASE  N %") on `progress`.
dem::BuildProgress pack_progress(Progress& progress) {
  return [&progress](const std::string& phase, double fraction) {
    char status[64];
    std::snprintf(status, sizeof status, "%.0f %%", 100.0 * fraction);
    progress.note("pack: " + phase, status);
  };
}

}  // namespace

dem::SampleGeometry obtain_sample(const dem::Scenario& sc, dem::SampleStats& stats) {
  Progress progress;
  dem::SampleGeometry g = dem::make_sample(sc, stats, nullptr, pack_progress(progress));
  progress.finish();
  return g;
}

dem::ScenarioEngine obtain_engine(const dem::Scenario& sc, int threads, dem::SampleCache* cache) {
  Progress progress;
  dem::ScenarioEngine built = dem::engine_from_scenario(sc, threads, pack_progress(progress), cache);
  progress.finish();
  return built;
}

nlohmann::json sample_source(const dem::Scenario& sc, const dem::SampleCache& cache, const dem::SampleStats& stats,
                             double setup_s, bool quiet) {
  nlohmann::json t = {{"setup_s", setup_s}};
  if (sc.sample.load) {
    t["source"] = "file";
    return t;
  }
  const bool cached = !cache.dir.empty();
  t["source"] = cached && cache.hit ? "cache" : "built";
  if (cached) t["cache_file"] = std::filesystem::absolute(cache.file).string();
  if (cached && cache.hit) {
    t["read_s"] = cache.seconds;
  } else {
    t["packing_s"] = stats.packing_seconds;
    if (cached) t["build_s"] = cache.seconds;  // packing, bonds and the cache file's write
  }
  if (!quiet && cached) {
    if (cache.hit)
      std::printf("sample: from the cache %s (read in %.3f s; no packing)\n", cache.file.string().c_str(), cache.seconds);
    else
      std::printf("sample: built in %.2f s (packing %.2f s), written to the cache %s\n", cache.seconds,
                  stats.packing_seconds, cache.file.string().c_str());
  }
  if (!cache.warning.empty()) std::fprintf(stderr, "thermodem: warning: %s\n", cache.warning.c_str());
  return t;
}

dem::StageKind kind_of(const dem::Stage& s) {
  if (std::holds_alternative<dem::DilatometryStage>(s)) return dem::StageKind::dilatometry;
  if (std::holds_alternative<dem::TensileStage>(s)) return dem::StageKind::tensile;
  if (std::holds_alternative<dem::RelaxStage>(s)) return dem::StageKind::relax;
  if (std::holds_alternative<dem::ThermalStage>(s)) return dem::StageKind::thermal;
  return dem::StageKind::schedule;
}

bool has_thermal_stage(const dem::Scenario& sc) {
  return std::any_of(sc.stages.begin(), sc.stages.end(),
                     [](const dem::Stage& s) { return std::holds_alternative<dem::ThermalStage>(s); });
}

// --checkpoint-at counts master time, which only schedule stages have.
void check_checkpoint_options(const dem::Scenario& sc, const CheckpointOptions& ck) {
  if (ck.at_master_times_s.empty()) return;
  std::string kinds;
  for (const dem::Stage& s : sc.stages) {
    if (kind_of(s) == dem::StageKind::schedule) return;
    kinds += (kinds.empty() ? "" : ", ") + std::string(dem::stage_kind_name(kind_of(s)));
  }
  throw std::invalid_argument("--checkpoint-at: master times [s] exist only in schedule stages, and scenario " + dem::origin_of(sc) +
                              " has none (its stages: " + kinds +
                              "); use --checkpoint-every N (iterations) or --checkpoint-seconds M (wall time)");
}

}  // namespace thermodem
