// The stepper: the ramp goes on across advances (a schedule cut into master steps of whole
// increments gives the direct ramp's bits, any cut its iterations), relaxation on the
// outputs, inputs checked, every advance recorded.
#include "support/lattice.hpp"
#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

using namespace dem;

namespace {

constexpr double kT0 = 723.15;
constexpr double kAlphaGlass = 11.6e-6;  // [1/K]

// A 6x6x6 lattice whose central 2x2x2 block is a stiffer, less expanding inclusion, so that
// cooling builds internal stresses (no failure).
Engine two_phase_engine() {
  SampleGeometry g = testing::cubic_lattice(6, 1e-4);
  for (std::size_t e = 0; e < g.size(); ++e) {
    const Vec3 c = g.position[e] / 1e-4;
    if ((c.array() > 2.0).all() && (c.array() < 4.0).all()) g.phase[e] = Phase::inclusion;
  }
  Material inclusion = testing::glass();
  inclusion.E_mu_Pa *= 4.7;
  inclusion.alpha_mu_per_K = 7.6e-6;
  inclusion.density_kg_per_m3 = 3970;
  EngineSettings es;
  es.integrator.local_damping = 0.3;
  es.reference_temperature_K = kT0;
  return Engine(g, {testing::glass(), inclusion}, es);
}

Stepper two_phase_stepper(const StepperSettings& settings) { return Stepper(two_phase_engine(), settings); }

StepperSettings mode(Relaxation r) {
  StepperSettings s;
  s.relaxation = r;
  return s;
}

// What the master reads, as the stepper computes it from a probe and the reference lengths.
struct Reading {
  std::uint64_t iteration = 0;
  double T_K = 0, sigma[3] = {0, 0, 0}, eps[3] = {0, 0, 0};
};
Reading reading(const StepperOutputs& o) {
  Reading r;
  r.iteration = o.iteration;
  r.T_K = o.T_K;
  std::memcpy(r.sigma, o.sigma_Pa, sizeof r.sigma);
  std::memcpy(r.eps, o.eps, sizeof r.eps);
  return r;
}
Reading reading(const Engine& e, const Vec3& reference_length) {
  const BoxProbe p = probe_box(e);
  Reading r;
  r.iteration = e.iteration();
  r.T_K = e.temperature();
  for (int a = 0; a < 3; ++a) {
    r.sigma[a] = p.stress[a];
    r.eps[a] = (p.length[a] - reference_length[a]) / reference_length[a];
  }
  return r;
}
bool same_bits(const Reading& a, const Reading& b) {
  return a.iteration == b.iteration && std::memcmp(&a.T_K, &b.T_K, sizeof a.T_K) == 0 &&
         std::memcmp(a.sigma, b.sigma, sizeof a.sigma) == 0 && std::memcmp(a.eps, b.eps, sizeof a.eps) == 0;
}

// The direct ramp: a dilatometry stage of delta_T_K at 0.05 K per iteration, no relaxation;
// the reading after every iteration (index = iterations done).
std::vector<Reading> direct_ramp(double delta_T_K) {
  Engine e = two_phase_engine();
  const Vec3 L0 = probe_box(e).length;
  std::vector<Reading> r{reading(e, L0)};
  DilatometryStage st;
  st.delta_T_K = delta_T_K;
  st.dT_per_iteration_K = 0.05;
  run_dilatometry(e, st, [&](const char*) { r.push_back(reading(e, L0)); });
  return r;
}

// One master step of the cooling kT0 -> kT0 - 100 K over 100 s (1 K/s) from t, as a master
// takes it: `step_K` long (the last one shorter), the input the schedule's T at the step's end
// (interpolated, so not the ramp's grid temperatures to the last bit). Returns the new time.
double cooling_step(Stepper& st, double t, double step_K) {
  const double t_end = 100.0;
  const double next = t + step_K >= t_end - 1e-9 ? t_end : t + step_K;
  st.set_temperature(kT0 + (kT0 - 100.0 - kT0) * (next / t_end));
  st.advance(next - t);
  return next;
}

// The whole cooling; the readings after each step.
std::vector<Reading> cool(Stepper& st, double step_K) {
  std::vector<Reading> out;
  for (double t = 0; t < 100.0;) {
    t = cooling_step(st, t, step_K);
    out.push_back(reading(st.outputs()));
  }
  return out;
}

}  // namespace

TEST_CASE("a ramp cut into master steps of whole increments gives the direct ramp's bits at every step",
          "[stepper]") {
  const std::vector<Reading> direct = direct_ramp(-100.0);
  REQUIRE(direct.size() == 2001);  // 100 K at 0.05 K per iteration
  for (const double step_K : {1.0, 10.0, 25.0}) {
    INFO("steps of " << step_K << " K");
    Stepper st = two_phase_stepper(mode(Relaxation::none));
    const std::vector<Reading> steps = cool(st, step_K);
    REQUIRE(steps.size() == static_cast<std::size_t>(std::lround(100.0 / step_K)));
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const auto it = static_cast<std::size_t>(std::lround((k + 1) * step_K / 0.05));
      INFO("step " << k);
      CHECK(steps[k].iteration == it);
      CHECK(same_bits(steps[k], direct[it]));
    }
    CHECK(st.state().history.records == steps.size());
  }
}

TEST_CASE("any cut of the ramp costs the direct ramp's iterations plus at most one per step, and ends near it",
          "[stepper]") {
  const std::vector<Reading> direct = direct_ramp(-100.0);
  for (const double step_K : {0.73, 3.3}) {
    INFO("steps of " << step_K << " K");
    Stepper st = two_phase_stepper(mode(Relaxation::none));
    const std::vector<Reading> steps = cool(st, step_K);
    // Whole increments plus, where a step ends between two of them, one iteration at its target.
    CHECK(steps.back().iteration >= 2000);
    CHECK(steps.back().iteration <= 2000 + steps.size());
    CHECK(steps.back().T_K == direct.back().T_K);  // the last target lies on the grid
    // Tolerance: the strain of one increment, alpha dT. The cuts move the temperature of a
    // few iterations by less than one increment (and insert them); the sample answers that
    // within its relaxation time, long before the end of a 2,000-iteration ramp.
    for (int a = 0; a < 3; ++a) CHECK(std::fabs(steps.back().eps[a] - direct.back().eps[a]) <= kAlphaGlass * 0.05);
  }
}

TEST_CASE("partial increments end each step on its target and the ramp goes on from its grid", "[stepper]") {
  Stepper st = two_phase_stepper(mode(Relaxation::none));
  st.set_temperature(kT0 - 0.03);  // within the first increment: one iteration at the target
  st.advance(1.0);
  CHECK(st.outputs().iteration == 1);
  CHECK(st.outputs().T_K == kT0 - 0.03);
  st.set_temperature(kT0 - 0.08);  // the first whole increment, then the target
  st.advance(1.0);
  CHECK(st.outputs().iteration == 3);
  CHECK(st.outputs().T_K == kT0 - 0.08);
  st.set_temperature(kT0 - 0.15);  // increments 2 and 3: on the grid from the anchor
  st.advance(1.0);
  CHECK(st.outputs().iteration == 5);
  CHECK(st.outputs().T_K == kT0 - 3 * 0.05);
  CHECK(st.state().ramp_increments == 3);
  // A reversal starts a new ramp from the sample's temperature.
  st.set_temperature(kT0);
  st.advance(1.0);
  CHECK(st.outputs().iteration == 8);
  CHECK(st.state().ramp_direction == 1);
  CHECK(std::fabs(st.outputs().T_K - kT0) <= kRampSnap * 0.05);
  // A hold: no iteration with relaxation none, and the ramp is over.
  st.set_temperature(kT0);
  st.advance(1.0);
  CHECK(st.outputs().iteration == 8);
  CHECK(st.state().ramp_direction == 0);
}

TEST_CASE("the ramp goes on across a restart from the stepper state", "[stepper]") {
  Stepper whole = two_phase_stepper(mode(Relaxation::none));
  const std::vector<Reading> a = cool(whole, 0.73);
  Stepper first = two_phase_stepper(mode(Relaxation::none));
  double t = 0;
  for (int k = 0; k < 60; ++k) t = cooling_step(first, t, 0.73);
  REQUIRE(first.state().ramp_increments > 0);
  Stepper second(Engine(first.engine().state()), first.state());  // as from a checkpoint
  while (t < 100.0) t = cooling_step(second, t, 0.73);
  CHECK(second.state().history.records == a.size());
  CHECK(same_bits(reading(second.outputs()), a.back()));
}

TEST_CASE("every_step relaxes each step until the outputs settle, and coarse and fine steps agree", "[stepper][slow]") {
  StepperSettings s = mode(Relaxation::every_step);
  s.relax_max_iterations = 3000;
  Stepper fine = two_phase_stepper(s), coarse = two_phase_stepper(s);
  const std::vector<Reading> f = cool(fine, 1.0), c = cool(coarse, 20.0);
  CHECK(f.back().T_K == c.back().T_K);
  CHECK(f.back().iteration > 2000 + 100);  // at least one relaxation iteration per step
  // The thermal strain is about -1.1e-3. Tolerance: 0.5 % of it, the residual of relaxing
  // each step until the outputs change by less than 1e-9 per iteration (the equilibrium
  // itself is unique: no failure).
  const double thermal = kAlphaGlass * 100.0;
  for (int a = 0; a < 3; ++a) {
    CHECK(f.back().eps[a] == Approx(c.back().eps[a]).margin(5e-3 * thermal));
    CHECK(f.back().eps[a] < -0.5 * thermal);
  }
  CHECK(fine.outputs().broken_bonds == 0);
}

TEST_CASE("hold relaxes only in a step that holds the temperature", "[stepper]") {
  StepperSettings s = mode(Relaxation::hold);
  s.relax_max_iterations = 3000;
  Stepper st = two_phase_stepper(s);
  for (int k = 1; k <= 10; ++k) {
    st.set_temperature(kT0 - k);
    st.advance(1.0);
  }
  CHECK(st.outputs().iteration == 200);  // a cooling runs as the direct ramp
  const StepperOutputs ramped = st.outputs();
  st.advance(1.0);  // the same input: a dwell
  const StepperOutputs held = st.outputs();
  CHECK(held.iteration > 200 + kRelaxCalmIterations);
  CHECK(held.iteration < 200 + s.relax_max_iterations);
  CHECK(held.T_K == ramped.T_K);
  // Relaxed: one more iteration moves no output by more than its tolerance.
  Stepper probe(Engine(st.engine().state()), st.state());
  probe.engine().iterate();
  const StepperOutputs next = probe.outputs();
  for (int a = 0; a < 3; ++a) {
    CHECK(std::fabs(next.eps[a] - held.eps[a]) <= s.relax_eps_tolerance);
    CHECK(std::fabs(next.sigma_Pa[a] - held.sigma_Pa[a]) <= s.relax_sigma_tolerance_Pa);
  }
  // The next ramp starts from the held temperature.
  st.set_temperature(kT0 - 11);
  st.advance(1.0);
  CHECK(st.outputs().iteration == held.iteration + 20);
  CHECK(st.state().ramp_anchor_K == held.T_K);
}

TEST_CASE("bad stepper inputs and settings are refused and leave the state usable", "[stepper]") {
  Stepper st = two_phase_stepper(StepperSettings{});
  CHECK_THROWS_WITH(st.set_temperature(std::nan("")), Catch::Contains("temperature"));
  CHECK_THROWS_WITH(st.set_temperature(-3.0), Catch::Contains("temperature"));
  CHECK_THROWS_WITH(st.advance(-1.0), Catch::Contains("master step"));
  const double bad[3] = {0.5, 0, 0};
  CHECK_THROWS(st.set_imposed_strain(bad));
  st.set_temperature(720.0);
  st.advance(1.0);
  CHECK(st.outputs().T_K == 720.0);
  StepperSettings s;
  s.relax_eps_tolerance = 0;
  CHECK_THROWS_WITH(two_phase_stepper(s), Catch::Contains("relax_eps_tolerance"));
  s = StepperSettings{};
  s.relax_sigma_tolerance_Pa = std::nan("");
  CHECK_THROWS_WITH(two_phase_stepper(s), Catch::Contains("relax_sigma_tolerance_Pa"));
  s = StepperSettings{};
  s.max_dT_per_iteration_K = -0.05;
  CHECK_THROWS_WITH(two_phase_stepper(s), Catch::Contains("max_dT_per_iteration_K"));
  Relaxation r = Relaxation::none;
  CHECK(relaxation_from_name("every_step", r));
  CHECK(r == Relaxation::every_step);
  CHECK_FALSE(relaxation_from_name("kinetic", r));
}

TEST_CASE("imposed strains displace the faces and the sample answers with stress", "[stepper]") {
  StepperSettings s = mode(Relaxation::every_step);
  s.boundary = Boundary::imposed_strain;
  s.relax_max_iterations = 4000;
  Stepper st = two_phase_stepper(s);
  const double eps[3] = {1e-4, 0, 0};
  st.set_imposed_strain(eps);
  st.advance(1.0);
  const StepperOutputs o = st.outputs();
  CHECK(o.eps[0] == Approx(1e-4).epsilon(1e-6));
  CHECK(std::abs(o.eps[1]) < 1e-9);
  CHECK(o.sigma_Pa[0] > 0);               // pulled: tension
  CHECK(o.sigma_Pa[1] > 0);               // laterally constrained: tension too
  CHECK(o.sigma_Pa[1] < o.sigma_Pa[0]);
}
