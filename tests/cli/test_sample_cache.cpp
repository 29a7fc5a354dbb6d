// The sample cache (setup/sample_cache.hpp): a sample read from it is the built one bit for bit,
// with the build's stats; every spec field is in the key; a damaged cache file is built again.
// Beside the CLI tests: the engine-only test build (THERMODEM_TEST_SCOPE=engine) has no setup/.
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/setup/sample_cache.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace dem;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("thermodem-test-cache-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::size_t files() const {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(path)) n += e.is_regular_file();
    return n;
  }
};

// 300 elements: a packing of a fraction of a second.
PackingSpec tiny_spec() {
  PackingSpec spec;
  spec.elements = 300;
  spec.box_side_m = 0.7e-3;
  spec.seed = 3;
  return spec;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every field of two samples, doubles by their bits.
bool same_sample(const SampleGeometry& a, const SampleGeometry& b) {
  bool same = same_bytes(a.position, b.position) && same_bytes(a.radius, b.radius) && same_bytes(a.phase, b.phase) &&
              same_bytes(a.bonds, b.bonds) && a.seed == b.seed && a.provenance == b.provenance &&
              std::memcmp(a.box_min.data(), b.box_min.data(), 3 * sizeof(double)) == 0 &&
              std::memcmp(a.box_max.data(), b.box_max.data(), 3 * sizeof(double)) == 0;
  for (int f = 0; f < kFaceCount; ++f) same = same && a.faces[f] == b.faces[f];
  return same;
}

}  // namespace

TEST_CASE("a sample read from the cache is the built sample bit for bit, with the build's stats", "[sample_cache]") {
  const TempDir dir("hit");
  const PackingSpec spec = tiny_spec();
  SampleStats fresh_stats;
  const SampleGeometry fresh = build_sample(spec, &fresh_stats);

  SampleCache cold{dir.path / "samples"};  // the folder does not exist yet
  SampleStats cold_stats;
  const SampleGeometry a = cached_build(spec, cold, cold_stats, {}, 1);
  CHECK_FALSE(cold.hit);
  CHECK(cold.warning.empty());
  CHECK(cold.file == sample_cache_file(cold.dir, spec));
  CHECK(fs::is_regular_file(cold.file));
  CHECK(same_sample(a, fresh));

  SampleCache warm{dir.path / "samples"};
  SampleStats warm_stats;
  const SampleGeometry b = cached_build(spec, warm, warm_stats, {}, 2);  // thread count not in the key
  CHECK(warm.hit);
  CHECK(warm.warning.empty());
  CHECK(warm.file == cold.file);
  CHECK(same_sample(b, fresh));
  // What compute_stats gives from the geometry, and what only the build counted, from the file.
  CHECK(warm_stats.elements == fresh_stats.elements);
  CHECK(warm_stats.bonds == fresh_stats.bonds);
  CHECK(warm_stats.coordination == fresh_stats.coordination);
  CHECK(warm_stats.solid_fraction == fresh_stats.solid_fraction);
  CHECK(warm_stats.fabric_eigenvalues == fresh_stats.fabric_eigenvalues);
  CHECK(warm_stats.max_overlap_ratio == fresh_stats.max_overlap_ratio);
  CHECK(warm_stats.min_element_bonds == fresh_stats.min_element_bonds);
  CHECK(warm_stats.delaunay_edges == fresh_stats.delaunay_edges);
  CHECK(warm_stats.dropped_edges == fresh_stats.dropped_edges);
  CHECK(warm_stats.delaunay_edges == warm_stats.bonds + warm_stats.dropped_edges);
  CHECK(warm_stats.packing_seconds == 0);  // nothing packed
  CHECK(dir.files() == 0);                 // the files are in samples/
}

TEST_CASE("every field of the packing spec is in the cache key", "[sample_cache]") {
  const PackingSpec base = tiny_spec();
  std::vector<PackingSpec> specs(8, base);
  specs[1].elements = 301;
  specs[2].box_side_m = std::nextafter(base.box_side_m, 1.0);  // one bit
  specs[3].radius_range = 0.3;
  specs[4].solid_fraction = 0.59;
  specs[5].seed = 4;
  specs[6].face_tolerance = 0.3;
  specs[7].boundary = PackingBoundary::walls;
  std::set<std::uint64_t> keys;
  std::set<fs::path> files;
  for (const PackingSpec& s : specs) {
    keys.insert(build_key(s));
    files.insert(sample_cache_file("c", s));
  }
  CHECK(keys.size() == specs.size());
  CHECK(files.size() == specs.size());
  CHECK(build_key(base) == build_key(tiny_spec()));
}

TEST_CASE("another seed or element count misses: its own file, its own sample", "[sample_cache]") {
  const TempDir dir("keys");
  PackingSpec a = tiny_spec();
  PackingSpec b = a;
  PackingSpec c = a;
  b.seed = 4;
  c.elements = 320;
  SampleStats st;
  for (const PackingSpec* s : {&a, &b, &c}) {
    SampleCache cache{dir.path};
    const SampleGeometry g = cached_build(*s, cache, st, {}, 1);
    CHECK_FALSE(cache.hit);
    CHECK(g.seed == s->seed);
    CHECK(g.size() == s->elements);
  }
  CHECK(dir.files() == 3);
  SampleCache again{dir.path};
  cached_build(b, again, st, {}, 1);
  CHECK(again.hit);
}

TEST_CASE("a cache file that does not read is built again and overwritten, with one warning naming it",
          "[sample_cache]") {
  const TempDir dir("bad");
  const PackingSpec spec = tiny_spec();
  SampleStats st;
  SampleCache first{dir.path};
  const SampleGeometry ref = cached_build(spec, first, st, {}, 1);
  const auto size = fs::file_size(first.file);

  SECTION("truncated") { fs::resize_file(first.file, size / 2); }
  SECTION("another format version") { detail::write_sample_for_test(ref, first.file, kSampleFormatVersion + 1); }
  SECTION("without the build counts") { write_sample(ref, first.file); }
  SECTION("another spec's sample under this key") {
    PackingSpec other = spec;
    other.seed = 9;
    write_sample(build_sample(other), first.file, SampleBuildCounts{1, 1});
  }
  SampleCache second{dir.path};
  const SampleGeometry g = cached_build(spec, second, st, {}, 1);
  CHECK_FALSE(second.hit);
  CHECK_THAT(second.warning, Contains(first.file.string()) && Contains("built again and overwritten"));
  CHECK(second.warning.find('\n') == std::string::npos);
  CHECK(same_sample(g, ref));
  SampleCache third{dir.path};  // the overwritten file reads
  CHECK(same_sample(cached_build(spec, third, st, {}, 1), ref));
  CHECK(third.hit);
  CHECK(third.warning.empty());
}

TEST_CASE("sample files carry optional build counts: both or neither", "[sample_cache][sample_file]") {
  const TempDir dir("counts");
  fs::create_directories(dir.path);
  SampleStats st;
  const SampleGeometry g = build_sample(tiny_spec(), &st);
  std::optional<SampleBuildCounts> counts;
  write_sample(g, dir.path / "with.h5", SampleBuildCounts{st.delaunay_edges, st.dropped_edges});
  CHECK(same_sample(read_sample(dir.path / "with.h5", &counts), g));
  REQUIRE(counts);
  CHECK(counts->delaunay_edges == st.delaunay_edges);
  CHECK(counts->dropped_edges == st.dropped_edges);
  CHECK(same_sample(read_sample(dir.path / "with.h5"), g));  // a reader that does not ask
  write_sample(g, dir.path / "without.h5");
  read_sample(dir.path / "without.h5", &counts);
  CHECK_FALSE(counts);
}
