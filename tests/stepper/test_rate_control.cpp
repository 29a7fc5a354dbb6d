// The rate-controlled ramp (core/temperature_ramp.hpp's RampControl): the increment's closed
// form, the increments a dilatometry and a Stepper take against the state they take them
// from, and a controlled ramp's end on its target.
#include "support/lattice.hpp"
#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace dem;

namespace {

constexpr double kT0 = 723.15;

}  // namespace

TEST_CASE("a controlled increment is the largest while K <= r U and scales as sqrt(r U / K) above", "[ramp]") {
  const RampControl c{1e-6, 1.0 / 16};
  const double dT = 0.05;
  CHECK(controlled_increment(dT, c, 0.0, 0.0) == dT);      // at rest, nothing stored: full rate
  CHECK(controlled_increment(dT, c, 1e-6, 1.0) == dT);     // K = r U: still full rate
  CHECK(controlled_increment(dT, c, 4e-6, 1.0) == dT / 2); // K = 4 r U: sqrt(1/4), exact in binary
  // In a steady ramp K grows as the rate squared: from K = q r U at the full rate, the increment
  // dT / sqrt(q) is the one at which K would be r U again (q = 9: a third, to round-off).
  CHECK(controlled_increment(dT, c, 9e-6, 1.0) == Approx(dT / 3).epsilon(1e-15));
  CHECK(controlled_increment(dT, c, 1.0, 1.0) == dT / 16);   // a burst: the floor
  CHECK(controlled_increment(dT, c, 1e-30, 0.0) == dT / 16); // motion with nothing stored: the floor
  CHECK_FALSE(RampControl{}.on());                           // off by default
}

TEST_CASE("a ramp step lands on its target and never passes it", "[ramp]") {
  const RampIncrement a = ramp_step(300.0, 290.0, 0.5);
  CHECK((a.T_K == 299.5 && !a.last));
  const RampIncrement b = ramp_step(290.2, 290.0, 0.5);  // would pass it: the target
  CHECK((b.T_K == 290.0 && b.last));
  const RampIncrement c = ramp_step(290.0 + 0.5 + 1e-9, 290.0, 0.5);  // within the snap
  CHECK((c.T_K == 290.0 && c.last));
  const RampIncrement d = ramp_step(280.0, 290.0, 0.5);  // heating
  CHECK((d.T_K == 280.5 && !d.last));
}

TEST_CASE("a controlled dilatometry takes each increment its state asks for and slows through the cracking",
          "[ramp]") {
  // Each increment from the state before it: the largest until the first break, then
  // controlled_increment of K and U (U read at the iterations the runner reads it).
  DilatometryStage d;
  d.delta_T_K = -400;
  d.dT_per_iteration_K = 1.0;
  d.relax_iterations = 10;
  d.fits = {{"alpha_all", kT0, kT0 - 400}};
  d.control = {1e-3, 1.0 / 8};
  Engine e = testing::cracking_inclusion_engine(3e7);
  DilatometryRun run(e, d);
  std::size_t checked = 0, slowed = 0;
  while (!run.done()) {
    const bool ramping = run.state().ramp_end_step == 0;
    const double T = e.temperature();
    // U as the runner reads it: anew at the start and at every kRampEnergyEvery-th iteration.
    const bool fresh = run.state().ramp_energy_J < 0 || e.iteration() % kRampEnergyEvery == 0;
    const double K = e.kinetic_energy(), U = e.elastic_energy();
    const bool cracked = e.broken_bonds() > 0;  // the largest increment until the first break
    run.step();
    if (!ramping || !fresh) continue;
    const double expected = cracked ? controlled_increment(d.dT_per_iteration_K, d.control, K, U) : d.dT_per_iteration_K;
    const double target = kT0 + d.delta_T_K;
    CHECK(e.temperature() == ramp_step(T, target, expected).T_K);
    ++checked;
    slowed += expected < d.dT_per_iteration_K;
  }
  const DilatometryResult r = run.result();
  CHECK(checked > 10);
  CHECK(slowed > 0);
  CHECK(r.broken_end > 0);
  CHECK(e.temperature() == kT0 - 400);  // the ramp ends on its target exactly
  // Slower than the fixed ramp's 400 iterations, faster than its floor's 3,200.
  CHECK(r.ramp_iterations > 400);
  CHECK(r.ramp_iterations < 3200);
  CHECK(r.slow_iterations > 0);
  CHECK(r.kinetic_ratio_peak > d.control.kinetic_ratio);  // a burst rang above the threshold
  // One fit point per kelvin of the ramp, as the fixed ramp takes (its last on the target).
  CHECK(r.fits[0].points == 400);
  CHECK(r.iterations == r.ramp_iterations + d.relax_iterations);
}

TEST_CASE("a controlled Stepper ramp lands on each input and refuses an imposed strain", "[ramp]") {
  StepperSettings s;
  s.max_dT_per_iteration_K = 1.0;
  s.relaxation = Relaxation::none;
  s.ramp_control = {1e-3, 1.0 / 8};
  Stepper st(testing::cracking_inclusion_engine(3e7), s);
  for (double T : {kT0 - 150.5, kT0 - 400.0}) {
    st.set_temperature(T);
    st.advance(1.0);
    CHECK(st.engine().temperature() == T);
  }
  CHECK(st.engine().broken_bonds() > 0);
  // 400 K at 1 K per iteration, slowed through the cracking, floored at 1/8 K.
  CHECK(st.engine().iteration() > 400);
  CHECK(st.engine().iteration() < 3200);
  StepperSettings imposed = s;
  imposed.boundary = Boundary::imposed_strain;
  CHECK_THROWS_WITH(Stepper(testing::cracking_inclusion_engine(3e7), imposed), Catch::Contains("free boundary"));
  StepperSettings bad = s;
  bad.ramp_control.min_fraction = 0;
  CHECK_THROWS_WITH(Stepper(testing::cracking_inclusion_engine(3e7), bad), Catch::Contains("min_fraction"));
}
