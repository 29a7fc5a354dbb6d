#include "thermodem/setup/sample_cache.hpp"

#include "thermodem/checkpoints/sample_file.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

namespace dem {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The sample of `cache.file` and its stats, or nullopt (with cache.warning) when the file does not
// read, lacks the build counts or is not a build of `spec` (seed, element count, box).
std::optional<SampleGeometry> read_cached(const PackingSpec& spec, SampleCache& cache, SampleStats& stats) {
  std::optional<SampleBuildCounts> counts;
  SampleGeometry g;
  try {
    g = read_sample(cache.file, &counts);
  } catch (const SampleFileError& e) {
    cache.warning = std::string("sample cache: ") + e.what() + ": built again and overwritten";
    return std::nullopt;
  }
  std::string why;
  if (!counts) why = "has no build counts (/delaunay_edges, /dropped_edges)";
  else if (g.seed != spec.seed || g.size() != spec.elements || !(g.box_min.isZero()) ||
           !(g.box_max.array() == spec.box_side_m).all())
    why = "is not a build of this spec (seed, elements or box differ)";
  if (!why.empty()) {
    cache.warning = "sample cache: " + cache.file.string() + " " + why + ": built again and overwritten";
    return std::nullopt;
  }
  stats = compute_stats(g);
  stats.delaunay_edges = counts->delaunay_edges;
  stats.dropped_edges = counts->dropped_edges;
  stats.packing_seconds = 0;  // no packing: from the cache
  return g;
}

}  // namespace

fs::path sample_cache_file(const fs::path& dir, const PackingSpec& spec) {
  char key[17];
  std::snprintf(key, sizeof key, "%016llx", static_cast<unsigned long long>(build_key(spec)));
  return dir / ("n" + std::to_string(spec.elements) + "-seed" + std::to_string(spec.seed) + "-" + key + ".h5");
}

SampleGeometry cached_build(const PackingSpec& spec, SampleCache& cache, SampleStats& stats,
                            const BuildProgress& progress, int threads) {
  const auto t0 = Clock::now();
  cache.file = sample_cache_file(cache.dir, spec);
  cache.warning.clear();
  std::error_code ec;
  if (fs::exists(cache.file, ec)) {
    if (std::optional<SampleGeometry> g = read_cached(spec, cache, stats)) {
      cache.hit = true;
      cache.seconds = seconds_since(t0);
      return std::move(*g);
    }
  }
  cache.hit = false;
  SampleGeometry g = build_sample(spec, &stats, progress, threads);
  try {
    fs::create_directories(cache.dir);
    write_sample(g, cache.file, SampleBuildCounts{stats.delaunay_edges, stats.dropped_edges});
  } catch (const std::exception& e) {  // SampleFileError, AtomicWriteError, filesystem_error
    cache.warning += (cache.warning.empty() ? "" : "; ") + std::string("sample cache: cannot write ") + cache.file.string() + " (" + e.what() +
                    "): the run goes on with the sample it built";
  }
  cache.seconds = seconds_since(t0);
  return g;
}

}  // namespace dem
