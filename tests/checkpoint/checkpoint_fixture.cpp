// The checkpoint tests' fixture (checkpoint_fixture.hpp).
#include "checkpoint/checkpoint_fixture.hpp"

#include "support/lattice.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

namespace ckfix {

using namespace dem;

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
Engine make_engine(bool field) {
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

}  // namespace ckfix
