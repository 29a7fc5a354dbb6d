// Sample files: bit-exact round trip, atomic write, and clear errors for bad files.
#include "thermodem/checkpoints/sample_file.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using dem::SampleFileError;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("thermodem-test-sample-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
};

dem::SampleGeometry make_sample() {
  dem::SampleGeometry s;
  // Values that do not survive a decimal round trip, a subnormal and extremes.
  s.position = {dem::Vec3(1.0 / 3.0, -2.5e-4, std::nextafter(1.0, 2.0)),
                dem::Vec3(1e-300, 4.9e-324, -0.0),
                dem::Vec3(0.1, 0.2, 0.3),
                dem::Vec3(std::numeric_limits<double>::max(), -1e-3, 7.0 / 9.0),
                dem::Vec3(2e-3, 2e-3, 2e-3)};
  s.radius = {1.0 / 7.0 * 1e-4, 3.3e-5, 4.0e-5, std::nextafter(5e-5, 1.0), 6e-5};
  s.phase = {dem::Phase::matrix, dem::Phase::inclusion, dem::Phase::matrix, dem::Phase::matrix,
             dem::Phase::inclusion};
  s.bonds = {{0, 1}, {0, 4}, {1, 2}, {2, 3}, {3, 4}};
  s.faces[0] = {0, 2};
  s.faces[1] = {4};
  s.faces[2] = {};  // an empty face
  s.faces[3] = {1, 3, 4};
  s.faces[4] = {};
  s.faces[5] = {0, 1, 2, 3, 4};
  s.box_min = dem::Vec3(-1.1e-3, -1.1e-3, -1.1e-3);
  s.box_max = dem::Vec3(1.1e-3, 1.1e-3, 1.0 / 3.0);
  s.seed = 0xDEADBEEFCAFEBABEull;
  s.provenance = "build_sample: elements=5, r\xc3\xa9sum\xc3\xa9\nsecond line";
  return s;
}

void check_equal(const dem::SampleGeometry& a, const dem::SampleGeometry& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    CHECK(a.position[k] == b.position[k]);
    CHECK(std::signbit(a.position[k].z()) == std::signbit(b.position[k].z()));
    CHECK(a.radius[k] == b.radius[k]);
    CHECK(a.phase[k] == b.phase[k]);
  }
  REQUIRE(a.bonds.size() == b.bonds.size());
  for (std::size_t k = 0; k < a.bonds.size(); ++k) {
    CHECK(a.bonds[k].i == b.bonds[k].i);
    CHECK(a.bonds[k].j == b.bonds[k].j);
  }
  for (int f = 0; f < dem::kFaceCount; ++f) CHECK(a.faces[f] == b.faces[f]);
  CHECK(a.box_min == b.box_min);
  CHECK(a.box_max == b.box_max);
  CHECK(a.seed == b.seed);
  CHECK(a.provenance == b.provenance);
}

}  // namespace

TEST_CASE("sample file: round trip is bit-exact and leaves no temporary", "[sample_file]") {
  TempDir dir("roundtrip");
  const fs::path file = dir.path / "s.h5";
  const dem::SampleGeometry s = make_sample();
  dem::write_sample(s, file);
  CHECK(dir.names() == std::vector<std::string>{"s.h5"});
  check_equal(s, dem::read_sample(file));

  // Overwriting an existing file goes through the same rename.
  dem::SampleGeometry t = s;
  t.seed = 5;
  t.provenance = std::string(200000, 'p');  // larger than a compact HDF5 attribute
  dem::write_sample(t, file);
  CHECK(dir.names() == std::vector<std::string>{"s.h5"});
  check_equal(t, dem::read_sample(file));

  // Two writes of the same sample give the same bytes (no timestamps in the file): HDF5's
  // timestamps have a resolution of one second, so the second write waits longer than that.
  const fs::path again = dir.path / "again.h5";
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  dem::write_sample(t, again);
  std::ifstream a(file, std::ios::binary), b(again, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
  const std::string bytes_b((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  CHECK(bytes_a == bytes_b);
}

TEST_CASE("sample file: an empty sample round-trips", "[sample_file]") {
  TempDir dir("empty");
  const fs::path file = dir.path / "empty.h5";
  dem::SampleGeometry s;
  dem::write_sample(s, file);
  check_equal(s, dem::read_sample(file));
}

TEST_CASE("sample file: bad files give SampleFileError naming the file", "[sample_file]") {
  TempDir dir("bad");
  const fs::path good = dir.path / "good.h5";
  dem::write_sample(make_sample(), good);

  SECTION("missing file") {
    const fs::path file = dir.path / "missing.h5";
    CHECK_THROWS_WITH(dem::read_sample(file), Contains(file.string()) && Contains("not found"));
  }
  SECTION("not an HDF5 file") {
    const fs::path file = dir.path / "text.h5";
    std::ofstream(file) << "this is not HDF5\n";
    CHECK_THROWS_WITH(dem::read_sample(file),
                      Contains(file.string()) && Contains("not an HDF5 file"));
  }
  SECTION("truncated file") {
    const fs::path file = dir.path / "half.h5";
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(file, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    CHECK_THROWS_AS(dem::read_sample(file), SampleFileError);
    CHECK_THROWS_WITH(dem::read_sample(file), Contains(file.string()) && Contains("truncated"));
  }
  SECTION("wrong format version") {
    const fs::path file = dir.path / "v2.h5";
    dem::detail::write_sample_for_test(make_sample(), file, 2);
    CHECK_THROWS_WITH(dem::read_sample(file),
                      Contains(file.string()) && Contains("format version 2") &&
                          Contains("version 1"));
  }
  SECTION("incomplete file: a missing dataset or attribute is named") {
    for (const std::string path : {"/elements/radius", "/faces/z_plus", "/bonds", "/box/max",
                                   "/format_version", "/seed"}) {
      const fs::path file = dir.path / "incomplete.h5";
      dem::detail::write_sample_for_test(make_sample(), file, 1, path);
      CHECK_THROWS_WITH(dem::read_sample(file), Contains(file.string()) && Contains(path));
    }
  }
}

TEST_CASE("sample file: inconsistent geometry is refused on write", "[sample_file]") {
  TempDir dir("invalid");
  const fs::path file = dir.path / "s.h5";
  dem::SampleGeometry s = make_sample();
  SECTION("bond with i >= j") {
    s.bonds[0] = {1, 0};
    CHECK_THROWS_WITH(dem::write_sample(s, file), Contains("/bonds/pairs[0]") && Contains("i < j"));
  }
  SECTION("bond index out of range") {
    s.bonds.back() = {3, 5};
    CHECK_THROWS_WITH(dem::write_sample(s, file), Contains("/bonds/pairs[4]") && Contains("N = 5"));
  }
  SECTION("face id out of range") {
    s.faces[1] = {9};
    CHECK_THROWS_WITH(dem::write_sample(s, file), Contains("/faces/x_plus[0]"));
  }
  SECTION("sizes differ") {
    s.radius.pop_back();
    CHECK_THROWS_WITH(dem::write_sample(s, file), Contains("/elements/radius"));
  }
  CHECK(dir.names().empty());
}

TEST_CASE("sample file: an unwritable target is an error", "[sample_file]") {
  TempDir dir("unwritable");
  const fs::path file = dir.path / "no" / "such" / "folder" / "s.h5";
  CHECK_THROWS_WITH(dem::write_sample(make_sample(), file),
                    Contains(file.string()) && Contains("cannot write"));
}
