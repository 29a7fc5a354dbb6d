// Free thermal expansion by the free-length update (eq. 16-17): a free sample grows by
// alpha dT L with no residual force once relaxed.
#include "support/lattice.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

using namespace dem;

TEST_CASE("a free lattice expands by alpha dT and carries no force once relaxed", "[thermal][slow]") {
  for (double alpha : {7.6e-6, 11.6e-6, -2e-6}) {
    Material m = testing::glass();
    m.alpha_mu_per_K = alpha;
    EngineSettings s;
    s.integrator.local_damping = 0.3;
    Engine engine(testing::cubic_lattice(6, 1e-4), {m}, s);
    DilatometryStage stage;
    stage.delta_T_K = 200.0;
    stage.dT_per_iteration_K = 0.05;
    stage.relax_iterations = 6000;
    const DilatometryResult r = run_dilatometry(engine, stage);
    for (int a = 0; a < 3; ++a) CHECK(r.alpha_M[a] == Approx(alpha).epsilon(1e-6));
    // Bond forces vanish to round-off: relative to the force of a fully blocked expansion.
    CHECK(r.residual_force_ratio < 1e-9);
  }
}

TEST_CASE("the free length follows l0 (1 + alpha dT) with no force in a free pair", "[thermal]") {
  EngineSettings s;
  s.integrator.local_damping = 0.5;
  Engine engine(testing::bonded_pair(), {testing::glass()}, s);
  engine.set_temperature(s.reference_temperature_K - 430.0);
  engine.iterate(4000);
  const double L = (engine.elements().position.get(1) - engine.elements().position.get(0)).norm();
  CHECK(L == Approx(1e-4 * (1 - 11.6e-6 * 430.0)).epsilon(1e-12));
  CHECK(max_bond_force(engine) < 1e-9 * bond_constants(engine.elements(), engine.bonds(), 0).k_axial * 1e-4 * 11.6e-6 * 430.0);
}
