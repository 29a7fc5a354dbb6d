// The stepper: master time to DEM iterations, coarse and fine master steps agree, inputs are
// checked, and every advance is recorded.
#include "stepper/stepper.hpp"
#include "support/lattice.hpp"

#include <catch2/catch.hpp>

using namespace dem;

namespace {

// A 6x6x6 lattice whose central 2x2x2 block is a stiffer, less expanding inclusion, so that
// cooling builds internal stresses (no failure).
Stepper two_phase_stepper(const StepperSettings& settings) {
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
  es.reference_temperature_K = 723.15;
  return Stepper(Engine(g, {testing::glass(), inclusion}, es), settings);
}

// Cools 723.15 -> 623.15 K over 100 s of master time in steps of h seconds (1 K/s).
StepperOutputs cool(double h, StepperSettings s) {
  Stepper st = two_phase_stepper(s);
  const int steps = static_cast<int>(std::lround(100.0 / h));
  for (int k = 1; k <= steps; ++k) {
    st.set_temperature(723.15 - 100.0 * k / steps);
    st.advance(h);
  }
  REQUIRE(st.state().history.records == static_cast<std::uint64_t>(steps));
  return st.outputs();
}

}  // namespace

TEST_CASE("coarse and fine master steps give the same outputs within the stated tolerance", "[stepper]") {
  StepperSettings s;
  s.relax_kinetic_ratio = 1e-4;
  s.relax_max_iterations = 3000;
  const StepperOutputs fine = cool(1.0, s), coarse = cool(20.0, s);
  CHECK(fine.master_time_s == Approx(100.0));
  CHECK(coarse.master_time_s == Approx(100.0));
  CHECK(fine.T_K == coarse.T_K);
  // The thermal strain is about -1.1e-3. Tolerance: 0.5 % of it, the residual of relaxing
  // each step to 1e-4 of its kinetic-energy peak (the equilibrium itself is unique: no failure).
  const double thermal = 11.6e-6 * 100.0;
  for (int a = 0; a < 3; ++a) {
    CHECK(fine.eps[a] == Approx(coarse.eps[a]).margin(5e-3 * thermal));
    CHECK(fine.eps[a] < -0.5 * thermal);
  }
  CHECK(fine.broken_bonds == 0);
}

TEST_CASE("advance ramps at no more than max_dT_per_iteration", "[stepper]") {
  StepperSettings s;
  s.max_dT_per_iteration_K = 0.05;
  s.relax_max_iterations = 0;
  Stepper st = two_phase_stepper(s);
  st.set_temperature(713.15);  // 10 K below: 200 iterations of 0.05 K
  st.advance(5.0);
  CHECK(st.outputs().iteration == 200);
  CHECK(st.outputs().T_K == 713.15);
  CHECK(st.outputs().master_time_s == 5.0);
}

TEST_CASE("bad stepper inputs are refused and leave the state usable", "[stepper]") {
  Stepper st = two_phase_stepper(StepperSettings{});
  CHECK_THROWS_WITH(st.set_temperature(std::nan("")), Catch::Contains("temperature"));
  CHECK_THROWS_WITH(st.set_temperature(-3.0), Catch::Contains("temperature"));
  CHECK_THROWS_WITH(st.advance(-1.0), Catch::Contains("master step"));
  const double bad[3] = {0.5, 0, 0};
  CHECK_THROWS(st.set_imposed_strain(bad));
  st.set_temperature(720.0);
  st.advance(1.0);
  CHECK(st.outputs().T_K == 720.0);
}

TEST_CASE("imposed strains displace the faces and the sample answers with stress", "[stepper]") {
  StepperSettings s;
  s.boundary = Boundary::imposed_strain;
  s.relax_kinetic_ratio = 1e-4;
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
