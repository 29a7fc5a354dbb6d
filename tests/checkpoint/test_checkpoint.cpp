// Checkpoints (DESIGN §4): bit-exact round trips through HDF5 files and Boost buffers, restarts
// that continue bit for bit, atomic writes, and CheckpointError for every damaged input.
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
using Catch::Matchers::Contains;

namespace {

constexpr double kA = 1e-4;          // lattice spacing [m]
constexpr double kPull = 2.0;        // face velocity [m/s]: stretches x fast enough to break
constexpr double kSigmaF = 5.15e7;    // failure threshold [Pa], reached within 200 iterations

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("thermodem-test-checkpoint-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
};

std::vector<char> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}
void put_bytes(const fs::path& file, const std::vector<char>& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A 6x6x6 glass lattice pulled apart along x, warmed, with random velocities: 200 iterations
// in, some bonds are broken and every state array holds non-trivial values.
// With `field`, under a temperature field (a slope along x about 350 K) instead of 350 K.
Engine make_engine(bool field = false) {
  Material glass = testing::glass();
  glass.sigma_f_mu_Pa = kSigmaF;
  glass.conductivity_W_per_m_K = 1.0 / 3.0;
  glass.specific_heat_J_per_kg_K = 840.0 / 7.0;
  Material unused = testing::glass();  // phase 1, no element: keeps an infinite sigma_f
  unused.name = "alumina (unused)";
  EngineSettings s;
  s.integrator.local_damping = 0.05;
  s.threads = 1;
  Engine e(testing::cubic_lattice(6, kA), {glass, unused}, s);
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> v(0.0, 0.2), w(0.0, 1e3);
  ElementStore& el = e.mutable_elements();
  for (std::size_t k = 0; k < el.size(); ++k) {
    el.velocity.set(k, Vec3(v(rng), v(rng), v(rng)));
    el.angular_velocity.set(k, Vec3(w(rng), w(rng), w(rng)));
  }
  e.impose_face_velocity(Face::x_minus, 0, -kPull);
  e.impose_face_velocity(Face::x_plus, 0, kPull);
  e.set_temperature(350.0);
  if (field) {
    std::vector<double> T(el.size());
    for (std::size_t k = 0; k < el.size(); ++k) T[k] = 350.0 + 1e5 / 3.0 * (el.position.get(k).x() - 3 * kA);
    e.set_temperature_field(T);
  }
  e.iterate(200);
  return e;
}

StepperState make_stepper() {
  StepperState s;
  s.settings.max_dT_per_iteration_K = 0.025;
  s.settings.relaxation = Relaxation::every_step;
  s.settings.relax_sigma_tolerance_Pa = 1.0 / 3.0e-3;
  s.settings.relax_eps_tolerance = 1.0 / 3.0e9;
  s.settings.relax_max_iterations = 1234;
  s.ramp_anchor_K = 700.0 / 3.0 + 400;
  s.ramp_increments = 4321;
  s.ramp_direction = -1;
  s.ramp_energy_J = 1e-7 / 3;
  s.broken_start = 17;
  s.cracked = true;
  s.kinetic_ratio.peak = 1e-2 / 7;
  s.kinetic_ratio.sum = 1e-1 / 9;
  s.kinetic_ratio.n = 61;
  s.cracking_iterations = 1221;
  s.settings.thermal.on = true;
  s.settings.thermal.time_step_s = 1e-3 / 3;
  s.settings.thermal.scheme = 0;
  s.settings.thermal.iterations_per_step = 77;
  s.settings.thermal.broken_conductance_fraction = 0.1 / 3;
  s.settings.thermal.faces = 0x21;
  s.settings.thermal.initial_T_K = 1000.0 / 3;
  s.input_T_inf_K = 900.0 / 7;
  s.input_h_W_per_m2_K = 1e4 / 3;
  s.settings.ramp_control.kinetic_ratio = 1e-4 / 3;
  s.settings.ramp_control.min_fraction = 1.0 / 3;
  s.settings.boundary = Boundary::imposed_strain;
  s.master_time_s = 0.3;
  s.input_T_K = 351.0 / 7.0 + 300;
  s.input_eps[0] = 1e-4 / 3;
  s.input_eps[1] = -0.0;
  s.input_eps[2] = 4.9e-324;
  s.reference_length = Vec3(6e-4, 6e-4 + 1e-19, 1.0 / 3.0);
  for (int k = 0; k < 3; ++k) {  // three advances' records, folded into the digest
    HistoryRecord r;
    r.master_dt_s = 0.1 + k / 7.0;
    r.input_T_K = 300 + k / 3.0;
    r.input_eps[0] = k * 1e-5 / 3;
    r.input_eps[2] = -r.input_eps[0];
    r.outputs.master_time_s = 0.1 * (k + 1);
    r.outputs.iteration = 100u * k + 7;
    r.outputs.T_K = 300 + k / 9.0;
    r.outputs.sigma_Pa[0] = 1e6 / (k + 3.0);
    r.outputs.sigma_Pa[1] = -2e5 / 3.0;
    r.outputs.eps[2] = 1e-4 / (k + 1.0);
    r.outputs.broken_bonds = k;
    r.outputs.bonds = 1000 + k;
    s.history = extended(s.history, r);
  }
  return s;
}

// A tensile test's state mid-way, every field away from its default.
StageState make_stage() {
  StageState s;
  s.kind = StageKind::tensile;
  s.step = 1234;
  s.first_iteration = 99;
  s.T_start_K = 293.15 + 1.0 / 3.0;
  s.length_start = Vec3(6e-4, 6e-4 - 1e-19, 5.9e-4);
  s.broken_start = 17;
  for (int k = 0; k < 2; ++k) {
    FitSums f;
    for (int m = 0; m < 5 + k; ++m) f.add(1e-6 * (m + 1) / 3.0, Vec3(m / 7.0, -m / 9.0, 1e9 * m));
    s.fits.push_back(f);
  }
  s.first_break_T_K = 611.25;
  s.ramp_end_step = 1200;
  s.ramp_grid = 1199;
  s.ramp_energy_J = 2e-7 / 3;
  s.slow_steps = 77;
  s.kinetic_ratio.peak = 1e-3 / 7;
  s.kinetic_ratio.sum = 1e-2 / 9;
  s.kinetic_ratio.n = 500;
  s.holding = true;
  s.hold_step = 5;
  s.breaking_before = false;
  s.eps = Vec3(1e-4 / 3, -2e-5, -0.0);
  s.eps_peak = Vec3(9e-5, -1.9e-5, 4.9e-324);
  s.peak_Pa = 1.0e7 / 3.0;
  s.failed = true;
  s.sigma_f_M_Pa = 1.0e7 / 3.0;
  s.strain_at_peak = 9e-5;
  s.master_time_s = 8600.0 / 7.0;
  s.T_min_K = 293.15;
  s.T_max_K = 493.15;
  s.records_start = 3;
  s.first_break_time_s = 0.125 / 3;
  return s;
}

Checkpoint make_checkpoint(const Engine& e) {
  Checkpoint c;
  c.code_version = THERMODEM_VERSION;
  c.scenario_name = "checkpoint-test";
  c.scenario_text = "# a scenario\nsample:\n  lattice: 6\nmaterials: {glass: {E_mu: 5.2e12 Pa}}\n  é ü\n";
  c.engine = e.state();
  c.stepper = make_stepper();
  c.stage = make_stage();
  c.run.stage_index = 2;
  c.run.results = R"({"sample": {"name": "checkpoint-test", "E_lower_Pa": 1.0689e11}, "stages": [{"type": "relax"}]})";
  c.run.timeseries = {12345, 0x0123456789abcdefull};
  c.run.history = {678, 0xfedcba9876543210ull};
  c.meta = {"2024-06-11T12:00:00Z", "testhost", "/tmp/run", 12.5, "/tmp/scenarios", "0123456789abcdef"};
  return c;
}

// --- bit-for-bit comparison, written independently of the field list -----------------------

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
template <class T>
bool same(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
bool same(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }
bool same(const Vec3Array& a, const Vec3Array& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }
bool same(const QuatArray& a, const QuatArray& b) { return same(a.w, b.w) && same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }
bool same(const double (&a)[3], const double (&b)[3]) { return std::memcmp(a, b, sizeof a) == 0; }

#define CHECK_SAME(field) CHECK(same(a.field, b.field))

void check_same(const Checkpoint& a, const Checkpoint& b) {
  CHECK(a.format_version == b.format_version);
  CHECK(a.code_version == b.code_version);
  CHECK(a.scenario_text == b.scenario_text);
  CHECK(a.scenario_name == b.scenario_name);
  CHECK(a.meta.created_utc == b.meta.created_utc);
  CHECK(a.meta.host == b.meta.host);
  CHECK(a.meta.run_directory == b.meta.run_directory);
  CHECK_SAME(meta.wall_seconds);
  CHECK(a.meta.scenario_directory == b.meta.scenario_directory);
  CHECK(a.meta.run_id == b.meta.run_id);
  CHECK(a.run.stage_index == b.run.stage_index);
  CHECK(a.run.results == b.run.results);
  CHECK((a.run.timeseries.bytes == b.run.timeseries.bytes && a.run.timeseries.checksum == b.run.timeseries.checksum));
  CHECK((a.run.history.bytes == b.run.history.bytes && a.run.history.checksum == b.run.history.checksum));

  CHECK(a.engine.settings.integrator.scheme == b.engine.settings.integrator.scheme);
  CHECK_SAME(engine.settings.integrator.phi);
  CHECK_SAME(engine.settings.integrator.local_damping);
  CHECK_SAME(engine.settings.integrator.time_step_s);
  CHECK_SAME(engine.settings.safety_factor_k);
  CHECK_SAME(engine.settings.reference_temperature_K);
  CHECK(a.engine.settings.threads == b.engine.settings.threads);
  CHECK(a.engine.settings.failure_rule == b.engine.settings.failure_rule);
  CHECK_SAME(engine.settings.nonlocal_radius_m);
  REQUIRE(a.engine.materials.size() == b.engine.materials.size());
  for (std::size_t k = 0; k < a.engine.materials.size(); ++k) {
    const Material &p = a.engine.materials[k], &q = b.engine.materials[k];
    CHECK(p.name == q.name);
    CHECK((same(p.E_mu_Pa, q.E_mu_Pa) && same(p.R_mu, q.R_mu) && same(p.nu_mu, q.nu_mu) &&
           same(p.alpha_mu_per_K, q.alpha_mu_per_K) && same(p.density_kg_per_m3, q.density_kg_per_m3) &&
           same(p.sigma_f_mu_Pa, q.sigma_f_mu_Pa) && same(p.conductivity_W_per_m_K, q.conductivity_W_per_m_K) &&
           same(p.specific_heat_J_per_kg_K, q.specific_heat_J_per_kg_K)));
  }
  for_each_element_array([&](const auto& f) {
    INFO("elements." << f.name);
    CHECK(same(a.engine.elements.*f.member, b.engine.elements.*f.member));
  });
  for_each_bond_state_array([&](const auto& f) {
    INFO("bonds." << f.name);
    CHECK(same(a.engine.bonds.*f.member, b.engine.bonds.*f.member));
  });
  for (std::size_t f = 0; f < a.engine.faces.size(); ++f) CHECK_SAME(engine.faces[f]);
  CHECK_SAME(engine.box_min);
  CHECK_SAME(engine.box_max);
  CHECK_SAME(engine.temperature_K);
  CHECK_SAME(engine.temperature_field_K);
  CHECK(a.engine.iteration == b.engine.iteration);
  CHECK(a.engine.breaking == b.engine.breaking);
  REQUIRE(a.engine.break_log.size() == b.engine.break_log.size());
  for (std::size_t k = 0; k < a.engine.break_log.size(); ++k) {
    const BreakEvent &p = a.engine.break_log[k], &q = b.engine.break_log[k];
    CHECK((p.iteration == q.iteration && same(p.temperature_K, q.temperature_K) && p.element == q.element &&
           p.bond == q.bond && same(p.position, q.position) && same(p.hydrostatic_Pa, q.hydrostatic_Pa)));
  }

  CHECK_SAME(stepper.settings.max_dT_per_iteration_K);
  CHECK(a.stepper.settings.relaxation == b.stepper.settings.relaxation);
  CHECK_SAME(stepper.settings.relax_sigma_tolerance_Pa);
  CHECK_SAME(stepper.settings.relax_eps_tolerance);
  CHECK_SAME(stepper.ramp_anchor_K);
  CHECK(a.stepper.ramp_increments == b.stepper.ramp_increments);
  CHECK(a.stepper.ramp_direction == b.stepper.ramp_direction);
  CHECK_SAME(stepper.ramp_energy_J);
  CHECK(a.stepper.broken_start == b.stepper.broken_start);
  CHECK(a.stepper.cracked == b.stepper.cracked);
  CHECK_SAME(stepper.kinetic_ratio.peak);
  CHECK_SAME(stepper.kinetic_ratio.sum);
  CHECK(a.stepper.kinetic_ratio.n == b.stepper.kinetic_ratio.n);
  CHECK(a.stepper.cracking_iterations == b.stepper.cracking_iterations);
  CHECK(a.stepper.settings.thermal.on == b.stepper.settings.thermal.on);
  CHECK_SAME(stepper.settings.thermal.time_step_s);
  CHECK(a.stepper.settings.thermal.scheme == b.stepper.settings.thermal.scheme);
  CHECK(a.stepper.settings.thermal.iterations_per_step == b.stepper.settings.thermal.iterations_per_step);
  CHECK_SAME(stepper.settings.thermal.broken_conductance_fraction);
  CHECK(a.stepper.settings.thermal.faces == b.stepper.settings.thermal.faces);
  CHECK_SAME(stepper.settings.thermal.initial_T_K);
  CHECK_SAME(stepper.input_T_inf_K);
  CHECK_SAME(stepper.input_h_W_per_m2_K);
  CHECK_SAME(stepper.settings.ramp_control.kinetic_ratio);
  CHECK_SAME(stepper.settings.ramp_control.min_fraction);
  CHECK(a.stepper.settings.relax_max_iterations == b.stepper.settings.relax_max_iterations);
  CHECK(a.stepper.settings.boundary == b.stepper.settings.boundary);
  CHECK_SAME(stepper.master_time_s);
  CHECK_SAME(stepper.input_T_K);
  CHECK_SAME(stepper.input_eps);
  CHECK_SAME(stepper.reference_length);
  CHECK(a.stepper.history.records == b.stepper.history.records);
  CHECK(a.stepper.history.checksum == b.stepper.history.checksum);

  CHECK(a.stage.kind == b.stage.kind);
  CHECK(a.stage.step == b.stage.step);
  CHECK(a.stage.first_iteration == b.stage.first_iteration);
  CHECK_SAME(stage.T_start_K);
  CHECK_SAME(stage.length_start);
  CHECK(a.stage.broken_start == b.stage.broken_start);
  REQUIRE(a.stage.fits.size() == b.stage.fits.size());
  for (std::size_t k = 0; k < a.stage.fits.size(); ++k) {
    const FitSums &p = a.stage.fits[k], &q = b.stage.fits[k];
    CHECK((p.n == q.n && same(p.sx, q.sx) && same(p.sxx, q.sxx) && same(p.sy, q.sy) && same(p.sxy, q.sxy)));
  }
  CHECK_SAME(stage.first_break_T_K);
  CHECK(a.stage.ramp_end_step == b.stage.ramp_end_step);
  CHECK(a.stage.ramp_grid == b.stage.ramp_grid);
  CHECK_SAME(stage.ramp_energy_J);
  CHECK(a.stage.slow_steps == b.stage.slow_steps);
  CHECK_SAME(stage.kinetic_ratio.peak);
  CHECK_SAME(stage.kinetic_ratio.sum);
  CHECK(a.stage.kinetic_ratio.n == b.stage.kinetic_ratio.n);
  CHECK(a.stage.holding == b.stage.holding);
  CHECK(a.stage.hold_step == b.stage.hold_step);
  CHECK(a.stage.breaking_before == b.stage.breaking_before);
  CHECK_SAME(stage.eps);
  CHECK_SAME(stage.eps_peak);
  CHECK_SAME(stage.peak_Pa);
  CHECK(a.stage.failed == b.stage.failed);
  CHECK_SAME(stage.sigma_f_M_Pa);
  CHECK_SAME(stage.strain_at_peak);
  CHECK_SAME(stage.master_time_s);
  CHECK_SAME(stage.T_min_K);
  CHECK_SAME(stage.T_max_K);
  CHECK(a.stage.records_start == b.stage.records_start);
  CHECK_SAME(stage.first_break_time_s);
}

// Iterates both engines n more steps and requires the same motion and damage, bit for bit.
void check_same_continuation(Engine& original, Engine& restarted, std::size_t n) {
  original.iterate(n);
  restarted.iterate(n);
  const ElementStore &a = original.elements(), &b = restarted.elements();
  CHECK(original.iteration() == restarted.iteration());
  CHECK(same(a.position, b.position));
  CHECK(same(a.velocity, b.velocity));
  CHECK(same(a.orientation, b.orientation));
  CHECK(same(a.angular_velocity, b.angular_velocity));
  CHECK(same(original.bonds().broken, restarted.bonds().broken));
  CHECK(original.break_log().size() == restarted.break_log().size());
}

// A damaged checkpoint must be refused, or read back unchanged when the damage hit only
// unused bytes (space HDF5 freed while the file grew); anything else is a failure. Returns
// whether it was refused. (After an HDF5 1.10 read of a corrupted object header, the library
// prints "infinite loop closing library" at exit: h5dump does the same on that file.)
bool refused_or_unchanged(const fs::path& file, const Checkpoint& original) {
  try {
    check_same(read_checkpoint(file), original);
    return false;
  } catch (const CheckpointError&) {
    return true;
  }
}

}  // namespace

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
  c.stepper.settings = {0.125, Relaxation::none, 1e-3, 1e-9, 77, Boundary::imposed_strain, RampControl{}};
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
