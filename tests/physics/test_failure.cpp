// Brittle failure (section 4.5): equivalent stress, the hydrostatic criterion and the
// breaking of exactly the bonds on the tensile side of the crack plane.
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"

#include <catch2/catch.hpp>

using namespace dem;

namespace {

constexpr double kA = 1e-4;  // bond length [m]

// Element 0 at the origin bonded to six neighbours whose directions all have a non-zero
// x component, so that the side of each against a crack plane normal to x is unambiguous.
SampleGeometry star() {
  SampleGeometry g;
  const Vec3 dirs[] = {{1, 0, 0}, {0.5, 0.8, 0.1}, {0.4, -0.3, 0.85}, {-1, 0.05, 0}, {-0.45, 0.7, -0.5}, {-0.6, -0.6, 0.4}};
  g.position.push_back(Vec3::Zero());
  for (const Vec3& d : dirs) g.position.push_back(kA * d.normalized());
  for (Index k = 0; k < 7; ++k) {
    g.radius.push_back(0.5 * kA);
    g.phase.push_back(Phase::matrix);
  }
  for (Index k = 1; k < 7; ++k) g.bonds.push_back({0, k});
  g.box_min = Vec3::Constant(-1.5 * kA);
  g.box_max = Vec3::Constant(1.5 * kA);
  return g;
}

// Stretches the star along x by eps (neighbours only: x -> x (1 + eps)) and re-evaluates.
void stretch_x(Engine& e, double eps) {
  ElementStore& el = e.mutable_elements();
  for (std::size_t k = 1; k < el.size(); ++k) el.position.x[k] *= 1.0 + eps;
  e.refresh_forces();
}

Engine make_star(double sigma_f) {
  Material m = testing::glass();
  m.sigma_f_mu_Pa = sigma_f;
  EngineSettings s;
  Engine e(star(), {m}, s);
  return e;
}

}  // namespace

TEST_CASE("equivalent stress of a stretched element: eq. 13 by hand", "[failure]") {
  Engine e = make_star(std::numeric_limits<double>::infinity());
  stretch_x(e, 1e-4);
  const ElementStore& el = e.elements();
  const BondStore& b = e.bonds();
  Mat3 hand = Mat3::Zero();
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3 r = el.position.get(b.j[k]) - el.position.get(0);  // r_ij from element 0
    const Vec3 f = -bond_result(el, b, k, e.evaluated_temperature_offset()).force_j;  // force on element 0
    hand += 0.5 * (r * f.transpose() + f * r.transpose());
  }
  hand /= 2.0 * e.element_volume(0);
  const Mat3 s = e.element_stress(0);
  CHECK((s - hand).norm() <= 1e-12 * hand.norm());
  CHECK(s(0, 0) > 0);  // stretched along x: tension positive
  // Omega_0 = sphere volume / solid fraction of the sample (7 spheres in the box).
  const double sphere = 4.0 / 3.0 * dem::kPi * std::pow(0.5 * kA, 3);
  CHECK(e.element_volume(0) == Approx(sphere / (7 * sphere / std::pow(3 * kA, 3))).epsilon(1e-12));
}

TEST_CASE("an element above sigma_f breaks exactly its bonds on the tensile side", "[failure]") {
  Engine probe = make_star(std::numeric_limits<double>::infinity());
  stretch_x(probe, 1e-4);
  const double hydro = probe.element_stress(0).trace() / 3.0;
  REQUIRE(hydro > 0);

  SECTION("below the threshold nothing breaks") {
    Engine e = make_star(1.02 * hydro);
    stretch_x(e, 1e-4);
    e.iterate();
    CHECK(e.broken_bonds() == 0);
  }
  SECTION("above it the x > 0 half breaks and stays broken") {
    Engine e = make_star(0.98 * hydro);
    stretch_x(e, 1e-4);
    e.iterate();
    REQUIRE(e.broken_bonds() == 3);
    e.refresh_forces();  // broken bonds carry nothing from the next evaluation on
    const BondStore& b = e.bonds();
    double crack = 0;  // the broken bonds' facets, each a face of element 0's Voronoi cell
    for (std::size_t k = 0; k < b.size(); ++k)
      if (b.broken[k]) {
        CHECK(b.facet_area[k] > 0);
        crack += b.facet_area[k];
      }
    CHECK(probe.crack_area_density() == 0.0);
    CHECK(e.crack_area_density() == Approx(crack / std::pow(3 * kA, 3)).epsilon(1e-12));
    CHECK(Engine(e.state()).crack_area_density() == e.crack_area_density());  // summed again on restore: the same bits
    for (std::size_t k = 0; k < b.size(); ++k) {
      const bool tensile_side = e.elements().position.x[b.j[k]] > 0;
      CHECK(static_cast<bool>(b.broken[k]) == tensile_side);
      if (b.broken[k]) CHECK(bond_result(e.elements(), b, k, e.evaluated_temperature_offset()).force_j.norm() == 0.0);
    }
    for (const BreakEvent& ev : e.break_log()) {
      CHECK(ev.element == 0);
      CHECK(ev.iteration == 0);
      CHECK(ev.hydrostatic_Pa >= 0.98 * hydro);
    }
    // Relaxed back, the criterion no longer holds and the bonds stay broken.
    stretch_x(e, -1e-4 / (1 + 1e-4));
    e.iterate(10);
    CHECK(e.broken_bonds() == 3);
  }
  SECTION("a frozen sample never breaks") {
    Engine e = make_star(0.5 * hydro);
    e.set_breaking(false);
    stretch_x(e, 1e-4);
    e.iterate(5);
    CHECK(e.broken_bonds() == 0);
  }
}

TEST_CASE("compression never breaks a bond", "[failure]") {
  Engine e = make_star(1.0);  // 1 Pa: any tension would break
  stretch_x(e, -1e-4);
  e.iterate();
  CHECK(e.element_stress(0).trace() < 0);
  CHECK(e.broken_bonds() == 0);
}

TEST_CASE("the principal direction sign rule is deterministic", "[failure]") {
  Mat3 s = Mat3::Zero();
  s(0, 0) = 1.0;
  s(1, 1) = 3.0;
  s(2, 2) = -2.0;
  CHECK((principal_direction(s) - Vec3::UnitY()).norm() < 1e-15);
  CHECK((principal_direction(-(-s)) - principal_direction(s)).norm() == 0.0);
  Mat3 t;
  t << 1, 0.5, 0, 0.5, 1, 0, 0, 0, 0.2;  // largest along (1, 1, 0)/sqrt 2
  const Vec3 d = principal_direction(t);
  CHECK(d.x() > 0);
  CHECK(std::abs(d.x() - d.y()) < 1e-12);
}

TEST_CASE("the phase timer of iterate() times every part and changes no bit", "[failure][engine]") {
  // A stretched star that breaks: the timed and the untimed runs must end in the same state.
  Engine probe = make_star(std::numeric_limits<double>::infinity());
  stretch_x(probe, 1e-3);
  const double hydro = probe.element_stress(0).trace() / 3.0;
  Engine timed = make_star(0.5 * hydro), plain = make_star(0.5 * hydro);
  stretch_x(timed, 1e-3);
  stretch_x(plain, 1e-3);
  IterationPhases phases;
  timed.set_phase_timer(&phases);
  timed.iterate(50);
  timed.set_phase_timer(nullptr);
  timed.iterate(5);  // untimed again: phases stay as they were
  plain.iterate(55);
  CHECK(timed.broken_bonds() > 0);
  CHECK(timed.broken_bonds() == plain.broken_bonds());
  for (std::size_t e = 0; e < timed.elements().size(); ++e) {
    CHECK(timed.elements().position.get(e) == plain.elements().position.get(e));
    CHECK(timed.elements().velocity.get(e) == plain.elements().velocity.get(e));
  }
  for (const double s : {phases.predict_s, phases.forces_s, phases.failure_s, phases.correct_s}) {
    CHECK(s > 0);
    CHECK(s < 1.0);  // 50 iterations of a 7-element star
  }
}
