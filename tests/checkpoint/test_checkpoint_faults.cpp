// Checkpoints (DESIGN §4): CheckpointError for every damaged input, atomic writes that keep the
// old file on failure, and the size and speed benchmark.
#include "checkpoint/checkpoint_fixture.hpp"
#include "support/lattice.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"
#include "thermodem/checkpoints/hdf5_lock.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/core/fnv1a.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <thread>

namespace fs = std::filesystem;
using namespace dem;
using namespace ckfix;
using Catch::Matchers::Contains;

TEST_CASE("unreadable checkpoint files raise CheckpointError naming the fault", "[checkpoint]") {
  TempDir dir("errors");
  const Checkpoint c = make_checkpoint(make_engine());
  const fs::path good = dir.path / "good.h5", bad = dir.path / "bad.h5";
  write_checkpoint(c, good);
  const std::vector<char> bytes = bytes_of(good);

  SECTION("missing") {
    CHECK_THROWS_WITH(read_checkpoint(dir.path / "nope.h5"), Contains("nope.h5") && Contains("not found"));
  }
  SECTION("text") {
    std::ofstream(bad) << "format: thermodem-checkpoint\n";
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("bad.h5") && Contains("not an HDF5 file"));
  }
  SECTION("truncated") {
    put_bytes(bad, std::vector<char>(bytes.begin(), bytes.begin() + bytes.size() / 2));
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("bad.h5") && Contains("truncated"));
  }
  SECTION("one flipped byte in the raw data of a dataset") {
    // Locate /elements/position_x by its bytes (random velocities make them unique).
    const auto& x = c.engine.elements.position.x;
    const char* image = reinterpret_cast<const char*>(x.data());
    const auto at = std::search(bytes.begin(), bytes.end(), image, image + x.size() * sizeof(double));
    REQUIRE(at != bytes.end());
    std::vector<char> damaged = bytes;
    damaged[static_cast<std::size_t>(at - bytes.begin()) + x.size() * sizeof(double) / 2 + 3] ^= 0x10;
    put_bytes(bad, damaged);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("/elements/position_x") && Contains("checksum"));
  }
  SECTION("a flipped byte anywhere is refused or harmless and never a crash") {
    std::size_t refused = 0, trials = 0;
    const std::size_t stride = bytes.size() / 400 + 1;
    for (std::size_t k = 0; k < bytes.size(); k += stride, ++trials) {
      std::vector<char> damaged = bytes;
      damaged[k] ^= 0x5a;
      put_bytes(bad, damaged);
      if (refused_or_unchanged(bad, c)) ++refused;
    }
    INFO(refused << " of " << trials << " flips refused");
    CHECK(refused > trials / 2);
  }
  SECTION("format version") {
    detail::CheckpointDefects d;
    d.format_version = kCheckpointFormatVersion + 1;
    detail::write_checkpoint_for_test(c, bad, d);
    const std::string readable = "reads versions 3 to " + std::to_string(kCheckpointFormatVersion);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("bad.h5") &&
                                                Contains("version " + std::to_string(kCheckpointFormatVersion + 1)) &&
                                                Contains(readable));
    d.format_version = 2;  // older than the oldest readable (format 3, tests/checkpoint/data/checkpoint_v3.h5)
    detail::write_checkpoint_for_test(c, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("version 2") && Contains(readable));
  }
  SECTION("format") {
    detail::CheckpointDefects d;
    d.format = "thermodem-sample";
    detail::write_checkpoint_for_test(c, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("/format") && Contains("thermodem-sample"));
  }
  SECTION("missing dataset or group") {
    detail::CheckpointDefects d;
    d.omit_path = "/elements/reference_position_x";
    detail::write_checkpoint_for_test(c, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("missing dataset /elements/reference_position_x"));
    d.omit_path = "/stage";
    detail::write_checkpoint_for_test(c, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("missing group /stage"));
    d.omit_path = "/run/results";
    detail::write_checkpoint_for_test(c, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("missing dataset /run/results"));
  }
  SECTION("inconsistent sizes") {
    Checkpoint short_broken = c;
    short_broken.engine.bonds.broken.pop_back();
    CHECK_THROWS_WITH(write_checkpoint(short_broken, bad), Contains("cannot write") && Contains("/bonds/broken"));
    CHECK_FALSE(fs::exists(bad));
    detail::CheckpointDefects d;
    d.check_sizes = false;
    detail::write_checkpoint_for_test(short_broken, bad, d);
    CHECK_THROWS_WITH(read_checkpoint(bad),
                      Contains("inconsistent sizes") && Contains("/bonds/broken") && Contains("/bonds/i"));
  }
  SECTION("an unknown stage kind") {
    Checkpoint wrong = c;
    wrong.stage.kind = static_cast<StageKind>(kStageKindCount);
    write_checkpoint(wrong, bad);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("/stage/kind") && Contains("not a known value"));
  }
  SECTION("a bond naming a missing element") {
    Checkpoint wrong = c;
    wrong.engine.bonds.j.back() = static_cast<Index>(wrong.engine.elements.size());
    write_checkpoint(wrong, bad);
    CHECK_THROWS_WITH(read_checkpoint(bad), Contains("/bonds/i, j"));
  }
}

TEST_CASE("damaged checkpoint state buffers raise CheckpointError", "[checkpoint]") {
  const Checkpoint c = make_checkpoint(make_engine());
  const std::vector<std::byte> good = serialize_checkpoint(c);
  std::vector<std::byte> b = good;
  const auto read = [&b] { return deserialize_checkpoint(b.data(), b.size()); };

  SECTION("magic") {
    b[0] ^= std::byte{1};
    CHECK_THROWS_WITH(read(), Contains("buffer") && Contains("not a thermodem state"));
    CHECK_THROWS_WITH(deserialize_checkpoint(b.data(), 3), Contains("not a thermodem state"));
  }
  SECTION("version") {
    b[8] = std::byte{4};  // a version-4 buffer (without the failure rule)
    CHECK_THROWS_WITH(read(), Contains("version 4") &&
                                  Contains("reads version " + std::to_string(kCheckpointFormatVersion)));
  }
  SECTION("truncated") {
    b.resize(b.size() / 2);
    CHECK_THROWS_WITH(read(), Contains("truncated"));
    b.resize(24);
    CHECK_THROWS_WITH(read(), Contains("truncated"));
  }
  SECTION("one flipped byte") {
    b[b.size() / 2] ^= std::byte{0x10};
    CHECK_THROWS_WITH(read(), Contains("checksum"));
  }
  SECTION("inconsistent sizes are refused on writing") {
    Checkpoint short_broken = c;
    short_broken.engine.bonds.broken.pop_back();
    CHECK_THROWS_WITH(serialize_checkpoint(short_broken), Contains("cannot write") && Contains("/bonds/broken"));
  }
  // Found by tests/fuzz/fuzz_state_buffer: a count behind a right checksum made Boost allocate
  // (and zero) what it announced before reading a byte of it, 5.7e18 bytes in the fuzzer's input.
  SECTION("a count beyond the bytes left, behind a right checksum") {
    const auto rechecksum = [&b] {
      const std::uint64_t length = b.size() - 28;
      std::memcpy(&b[12], &length, 8);
      const std::uint64_t sum = fnv1a(b.data(), b.size() - 8);  // over the length just written
      std::memcpy(&b[b.size() - 8], &sum, 8);
    };
    // /bonds/i: its count (8 bytes, little-endian) and then its values.
    const std::uint64_t n = c.engine.bonds.i.size();
    std::vector<std::byte> pattern(8 + 2 * sizeof(c.engine.bonds.i[0]));
    std::memcpy(pattern.data(), &n, 8);
    std::memcpy(pattern.data() + 8, c.engine.bonds.i.data(), pattern.size() - 8);
    const auto at = std::search(b.begin(), b.end(), pattern.begin(), pattern.end());
    REQUIRE(at != b.end());
    const std::uint64_t huge = std::uint64_t{1} << 60;
    std::memcpy(&*at, &huge, 8);
    rechecksum();
    CHECK_THROWS_WITH(read(), Contains("buffer: /bonds/i announces 1152921504606846976 items") &&
                                  Contains("bytes left of the state can hold"));
    // The materials' names (the one vector of strings): its count, 12 bytes before the first
    // name's length and text (the count, then Boost's 4-byte item version).
    b = good;
    const std::string& first = c.engine.materials.at(0).name;
    const std::uint64_t first_length = first.size();
    std::vector<std::byte> name_pattern(8 + first.size());
    std::memcpy(name_pattern.data(), &first_length, 8);
    std::memcpy(name_pattern.data() + 8, first.data(), first.size());
    const auto name_at = std::search(b.begin(), b.end(), name_pattern.begin(), name_pattern.end());
    REQUIRE(name_at - b.begin() >= 12);
    std::memcpy(&*(name_at - 12), &huge, 8);
    rechecksum();
    CHECK_THROWS_WITH(read(), Contains("buffer: /materials/name announces 1152921504606846976 strings"));
    // The fuzzer's own inputs, their length and checksum made right as the target does: a
    // vector's count, the archive signature's length, the materials' names' count. They were
    // found at format version 3: the version is this build's, so they reach the archive, and
    // each is refused at the first field its bytes land on in this version's layout (the third
    // at /engine/temperature_field_K, a format-6 count before /materials).
    const std::pair<const char*, const char*> found_inputs[] = {
        {"huge-vector-count.bin", "announces"},
        {"huge-string-length.bin", "does not start with Boost's signature"},
        {"huge-string-vector-count.bin", "bytes left of the state can hold"}};
    for (const auto& [file, why] : found_inputs) {
      INFO(file);
      std::ifstream in(fs::path(THERMODEM_SOURCE_DIR) / "tests/fuzz/regressions/state_buffer" / file, std::ios::binary);
      const std::vector<char> found((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      REQUIRE(found.size() > 28);
      b.resize(found.size());
      std::memcpy(b.data(), found.data(), found.size());
      const std::uint32_t version = kCheckpointFormatVersion;
      std::memcpy(&b[8], &version, 4);
      rechecksum();
      CHECK_THROWS_WITH(read(), Contains("buffer: ") && Contains(why));
    }
  }
  SECTION("any flipped byte") {
    const std::size_t stride = good.size() / 500 + 1;
    std::size_t refused = 0, trials = 0;
    for (std::size_t k = 0; k < good.size(); k += stride, ++trials) {
      b = good;
      b[k] ^= std::byte{0x5a};
      try {
        read();
      } catch (const CheckpointError&) {
        ++refused;
      }
    }
    CHECK(refused == trials);
  }
}

TEST_CASE("a checkpoint write leaves no temporary file and a failed one keeps the old file", "[checkpoint]") {
  TempDir dir("atomic");
  const fs::path file = dir.path / "state.h5";
  Checkpoint c = make_checkpoint(make_engine());
  write_checkpoint(c, file);
  CHECK(dir.names() == std::vector<std::string>{"state.h5"});
  const std::vector<char> before = bytes_of(file);

  Checkpoint next = c;
  next.engine.iteration += 1;
  SECTION("the temporary file cannot be created") {
    fs::create_directories(dir.path / ("state.h5.tmp-" + std::to_string(::getpid())) / "occupied");
    CHECK_THROWS_WITH(write_checkpoint(next, file), Contains("state.h5") && Contains("cannot write"));
  }
  SECTION("the folder is not writable") {
    if (::geteuid() == 0) {
      WARN("running as root: permissions do not stop writes, folder case not checked");
      return;
    }
    fs::permissions(dir.path, fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_AS(write_checkpoint(next, file), AtomicWriteError);  // the run fails (exit 1)
    fs::permissions(dir.path, fs::perms::owner_all);
  }
  SECTION("the folder does not exist") {
    CHECK_THROWS_AS(write_checkpoint(next, dir.path / "missing" / "state.h5"), AtomicWriteError);
    CHECK_FALSE(fs::exists(dir.path / "missing"));
  }
  CHECK(bytes_of(file) == before);
  CHECK(read_checkpoint(file).engine.iteration == c.engine.iteration);
}

TEST_CASE("checkpoint size and speed for 10000 elements", "[.bench]") {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  TempDir dir("bench");
  {
    const Checkpoint small = make_checkpoint(make_engine());
    write_checkpoint(small, dir.path / "small.h5");
    WARN("6x6x6 lattice: " << small.engine.elements.size() << " elements, " << small.engine.bonds.size()
                           << " bonds, HDF5 " << fs::file_size(dir.path / "small.h5") << " bytes, buffer "
                           << serialize_checkpoint(small).size() << " bytes");
  }
  PackingSpec spec;
  spec.elements = 10000;
  auto t0 = Clock::now();
  const SampleGeometry sample = build_sample(spec);
  const double build_s = seconds(t0);
  EngineSettings settings;
  settings.threads = 1;
  Material glass = testing::glass();
  glass.sigma_f_mu_Pa = kSigmaF;
  Engine e(sample, {glass, glass}, settings);
  e.iterate(2);
  Checkpoint c = make_checkpoint(e);
  const fs::path file = dir.path / "big.h5";
  constexpr int kRepeats = 5;
  t0 = Clock::now();
  for (int k = 0; k < kRepeats; ++k) write_checkpoint(c, file);
  const double write_s = seconds(t0) / kRepeats;
  Checkpoint back;
  t0 = Clock::now();
  for (int k = 0; k < kRepeats; ++k) back = read_checkpoint(file);
  const double read_s = seconds(t0) / kRepeats;
  check_same(c, back);
  std::vector<std::byte> buf;
  t0 = Clock::now();
  for (int k = 0; k < kRepeats; ++k) buf = serialize_checkpoint(c);
  const double ser_s = seconds(t0) / kRepeats;
  t0 = Clock::now();
  for (int k = 0; k < kRepeats; ++k) back = deserialize_checkpoint(buf.data(), buf.size());
  const double de_s = seconds(t0) / kRepeats;
  check_same(c, back);
  WARN(c.engine.elements.size() << " elements, " << c.engine.bonds.size() << " bonds (built in " << build_s
                                << " s): HDF5 " << fs::file_size(file) << " bytes, write " << write_s << " s, read "
                                << read_s << " s; buffer " << buf.size() << " bytes, serialize " << ser_s
                                << " s, deserialize " << de_s << " s");
}
