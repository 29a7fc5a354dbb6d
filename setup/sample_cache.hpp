// A folder of built samples, one file per distinct build (sample.build spec), so that the runs of
// a sweep, or any runs given the same folder, pack and bond each distinct sample once. The file
// is a sample file (checkpoints/sample_file.hpp) named by the spec's build_key
// (builder/sample_builder.hpp), with the build's counts; a sample read from it is the sample the
// builder gives, bit for bit, so a run's results do not depend on whether it hit the cache.
#pragma once

#include "thermodem/builder/sample_builder.hpp"

#include <filesystem>
#include <string>

namespace dem {

// A cache folder, and what one build through it did.
struct SampleCache {
  std::filesystem::path dir;   // the folder (created when missing); empty: no cache
  // Filled by cached_build (make_sample):
  std::filesystem::path file;  // the spec's file in `dir`
  bool hit = false;            // the sample was read from `file`; else built (and written to it)
  double seconds = 0;          // reading it, or building and writing it
  std::string warning;         // one line when `file` did not read (rebuilt and overwritten) or
                               // could not be written (the run goes on without it); else empty
};

// The file of `spec` in `dir`: n<elements>-seed<seed>-<build_key, 16 hex digits>.h5.
std::filesystem::path sample_cache_file(const std::filesystem::path& dir, const PackingSpec& spec);

// build_sample(spec, &stats, progress, threads) through cache.dir: the sample read from its file
// when that reads (stats from compute_stats and the file's counts, packing_seconds 0), else built
// and written to it atomically (a temporary renamed over it: two processes that build the same
// key at once both write the same bits, and a reader sees one whole file). Fills cache's outputs.
SampleGeometry cached_build(const PackingSpec& spec, SampleCache& cache, SampleStats& stats,
                            const BuildProgress& progress, int threads);

}  // namespace dem
