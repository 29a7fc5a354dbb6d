// Checkpoints (DESIGN §4): bit-exact round trips through HDF5 files and Boost buffers, restarts
// that continue bit for bit, files written from several threads at once.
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

TEST_CASE("the checkpoint fixture has broken bonds and a history", "[checkpoint]") {
  const Engine e = make_engine();
  CHECK(e.broken_bonds() > 0);
  CHECK(e.broken_bonds() < e.bonds().size());
  CHECK(e.break_log().size() == e.broken_bonds());
  CHECK(make_stepper().history.records == 3);
  CHECK(make_stage().fits.size() == 2);
}

// The digest folds each record's 16 words, little-endian, in the documented order
// (FORMAT.md): written out here by hand, independently of extended().
TEST_CASE("the history digest is FNV-1a over each record's 16 words in order", "[checkpoint]") {
  HistoryRecord r;
  r.master_dt_s = 10;
  r.input_T_K = 283.15;
  r.input_eps[1] = 1e-5;
  r.outputs.master_time_s = 20;
  r.outputs.iteration = 123456789;
  r.outputs.T_K = 283.15 - 1e-13;
  r.outputs.sigma_Pa[2] = -4.5e6;
  r.outputs.eps[0] = -1.9e-4;
  r.outputs.broken_bonds = 42;
  r.outputs.bonds = 13311;
  unsigned char words[16 * 8];
  const auto put = [&](int k, const void* v) { std::memcpy(words + 8 * k, v, 8); };
  put(0, &r.master_dt_s);
  put(1, &r.input_T_K);
  for (int a = 0; a < 3; ++a) put(2 + a, &r.input_eps[a]);
  put(5, &r.outputs.master_time_s);
  put(6, &r.outputs.iteration);
  put(7, &r.outputs.T_K);
  for (int a = 0; a < 3; ++a) put(8 + a, &r.outputs.sigma_Pa[a]);
  for (int a = 0; a < 3; ++a) put(11 + a, &r.outputs.eps[a]);
  put(14, &r.outputs.broken_bonds);
  put(15, &r.outputs.bonds);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 by its definition
  for (unsigned char b : words) h = (h ^ b) * 1099511628211ull;
  const HistoryDigest one = extended(HistoryDigest{}, r);
  CHECK(one.records == 1);
  CHECK(one.checksum == h);
  // Order matters: two records in the other order give another digest; one ulp changes it.
  HistoryRecord s = r;
  s.outputs.iteration += 1;
  CHECK(extended(extended({}, r), s).checksum != extended(extended({}, s), r).checksum);
  s = r;
  s.outputs.eps[0] = std::nextafter(s.outputs.eps[0], 0.0);
  CHECK(extended({}, s).checksum != one.checksum);
}

// DESIGN §4: a checkpoint's cost does not grow with the length of the history. A stepper
// advanced 10 and 2,000 times (at a constant temperature: no ramp) gives checkpoints and state
// buffers of the same size.
TEST_CASE("a checkpoint's size does not grow with the number of advances", "[checkpoint][slow]") {
  TempDir dir("bounded");
  EngineSettings settings;
  settings.threads = 1;
  Stepper st(Engine(testing::cubic_lattice(5, kA), {testing::glass()}, settings), StepperSettings{});
  auto sizes = [&] {
    Checkpoint c;
    c.engine = st.engine().state();
    c.stepper = st.state();
    write_checkpoint(c, dir.path / "c.h5");
    return std::make_pair(fs::file_size(dir.path / "c.h5"), serialize_checkpoint(c).size());
  };
  for (int k = 0; k < 10; ++k) st.advance(1.0);
  const auto few = sizes();
  for (int k = 0; k < 1990; ++k) st.advance(1.0);
  REQUIRE(st.state().history.records == 2000);
  const auto many = sizes();
  CHECK(many.first == few.first);
  CHECK(many.second == few.second);
}

TEST_CASE("HDF5 checkpoint round trip is bit-exact and a restart continues bit for bit", "[checkpoint]") {
  TempDir dir("hdf5");
  const bool field = GENERATE(false, true);  // uniform, and under a temperature field
  INFO((field ? "temperature field" : "uniform"));
  Engine original = make_engine(field);
  REQUIRE(original.temperature_field().empty() != field);
  const Checkpoint c = make_checkpoint(original);
  const fs::path file = dir.path / "state.h5";
  write_checkpoint(c, file);
  const Checkpoint r = read_checkpoint(file);
  check_same(c, r);
  Engine restarted(r.engine);
  check_same_continuation(original, restarted, 100);
}

TEST_CASE("Boost buffer checkpoint round trip is bit-exact and a restart continues bit for bit", "[checkpoint]") {
  const bool field = GENERATE(false, true);  // uniform, and under a temperature field
  INFO((field ? "temperature field" : "uniform"));
  Engine original = make_engine(field);
  REQUIRE(original.temperature_field().empty() != field);
  const Checkpoint c = make_checkpoint(original);
  const std::vector<std::byte> buf = serialize_checkpoint(c);
  REQUIRE(buf.size() > 28);
  CHECK(std::memcmp(buf.data(), "TDMSTATE", 8) == 0);
  const Checkpoint r = deserialize_checkpoint(buf.data(), buf.size());
  check_same(c, r);
  Engine restarted(r.engine);
  check_same_continuation(original, restarted, 100);
  CHECK(serialize_checkpoint(r) == buf);
}

// Threads (FMU instances of a parallel master) write and read files at once: each thread its
// own files, every read back bit for bit. (Debian 12's HDF5 is built thread-safe, so this
// passes without the library's lock too; the next test checks the lock.)
TEST_CASE("checkpoints and sample files written and read from several threads at once come back bit for bit",
          "[checkpoint][threads]") {
  TempDir dir("threads");
  const Engine e = make_engine();
  const Checkpoint c = make_checkpoint(e);
  SampleGeometry g = testing::cubic_lattice(5, 1e-4);
  constexpr int kThreads = 4, kRounds = 12;
  std::vector<std::string> errors(kThreads);
  std::vector<int> same(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      try {
        for (int r = 0; r < kRounds; ++r) {
          const fs::path ck = dir.path / ("c" + std::to_string(t) + ".h5");
          const fs::path sa = dir.path / ("s" + std::to_string(t) + ".h5");
          write_checkpoint(c, ck);
          write_sample(g, sa);
          const Checkpoint back = read_checkpoint(ck);
          const SampleGeometry gb = read_sample(sa);
          same[t] += serialize_checkpoint(back) == serialize_checkpoint(c) && gb.bonds.size() == g.bonds.size() &&
                     std::memcmp(gb.radius.data(), g.radius.data(), g.radius.size() * sizeof(double)) == 0;
        }
      } catch (const std::exception& x) {
        errors[t] = x.what();
      }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    INFO("thread " << t << ": " << errors[t]);
    CHECK(errors[t].empty());
    CHECK(same[t] == kRounds);
  }
}

// Every HDF5 entry point of the library holds its lock: while another thread holds it, a
// sample read or a checkpoint write waits, and goes on once it is released.
TEST_CASE("sample and checkpoint files wait for the HDF5 lock", "[checkpoint][threads]") {
  TempDir dir("lock");
  const Checkpoint c = make_checkpoint(make_engine());
  write_sample(testing::cubic_lattice(4, 1e-4), dir.path / "s.h5");
  for (int which = 0; which < 2; ++which) {
    std::atomic<bool> done{false};
    std::unique_lock<std::recursive_mutex> held(hdf5_library_mutex());
    std::thread t([&] {
      if (which == 0) read_sample(dir.path / "s.h5");
      else write_checkpoint(c, dir.path / "c.h5");
      done = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    CHECK_FALSE(done.load());  // waiting for the lock
    held.unlock();
    t.join();
    CHECK(done.load());
  }
}

// Every scalar away from its default, so that a field left out of the field list shows here.
TEST_CASE("an empty checkpoint with zero-length datasets and set scalars round trips", "[checkpoint]") {
  TempDir dir("empty");
  Checkpoint c;  // no elements, bonds, materials, breaks or history
  c.code_version = "0.0.0-test";
  EngineState& e = c.engine;
  e.settings.integrator = {Scheme::tchamwa_wielgosz, 1.5, 0.25, 1.0 / 3.0e9};
  e.settings.safety_factor_k = 7.5;
  e.settings.reference_temperature_K = 280.125;
  e.settings.threads = 3;
  e.settings.failure_rule = FailureRule::nonlocal;
  e.settings.nonlocal_radius_m = 2.5e-4;
  e.box_min = Vec3(-1.0 / 3.0, -0.0, 1e-300);
  e.box_max = Vec3(1, 2, std::numeric_limits<double>::max());
  e.temperature_K = 1234.5;
  e.iteration = (std::uint64_t{1} << 40) + 1;
  e.breaking = false;
  c.stepper.settings = {0.125, Relaxation::none, 1e-3, 1e-9, 77, Boundary::imposed_strain, RampControl{}, ThermalStepping{}};
  c.stepper.master_time_s = 1.0 / 7.0;
  c.stepper.input_T_K = 310;
  c.stepper.input_eps[1] = 1e-5;
  c.stepper.reference_length = Vec3(1e-3, 2e-3, 3e-3);
  c.stepper.history = {5, 0x1122334455667788ull};
  c.stage.kind = StageKind::schedule;
  c.stage.step = 4;
  c.stage.master_time_s = 40;
  c.run.stage_index = 1;
  c.meta = {"2024-01-01T00:00:00Z", "", "", std::numeric_limits<double>::infinity(), "", "fedcba9876543210"};
  write_checkpoint(c, dir.path / "empty.h5");
  check_same(c, read_checkpoint(dir.path / "empty.h5"));
  const auto buf = serialize_checkpoint(c);
  check_same(c, deserialize_checkpoint(buf.data(), buf.size()));
}

TEST_CASE("the same checkpoint writes the same bytes and h5diff excluding meta sees no difference", "[checkpoint]") {
  TempDir dir("same-bytes");
  Checkpoint c = make_checkpoint(make_engine());
  write_checkpoint(c, dir.path / "a.h5");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a timestamp would differ now
  write_checkpoint(c, dir.path / "b.h5");
  CHECK(bytes_of(dir.path / "a.h5") == bytes_of(dir.path / "b.h5"));
  c.meta = {"2025-01-01T00:00:00Z", "otherhost", "/elsewhere", 99.0, "/elsewhere", "another run"};
  write_checkpoint(c, dir.path / "c.h5");
  if (std::system("command -v h5diff >/dev/null 2>&1") != 0) {
    WARN("h5diff not found: the /meta exclusion is not checked");
    return;
  }
  const std::string a = (dir.path / "a.h5").string(), b = (dir.path / "c.h5").string();
  CHECK(WEXITSTATUS(std::system(("h5diff -q " + a + " " + b + " >/dev/null 2>&1").c_str())) == 1);
  CHECK(WEXITSTATUS(std::system(("h5diff -q --exclude-path /meta " + a + " " + b + " >/dev/null 2>&1").c_str())) == 0);
}
