// The probes (probes/probes.hpp) on a hand-made sample whose answers are closed forms: a simple
// cubic lattice bonded only to its 6 nearest neighbours, stretched affinely along x. Only the
// x bonds change length (by eps * a), none turns, so each carries the axial force of eq. (16),
// F = E_mu S eps with S = pi r_b^2, r_b = R_mu (r_i + r_j) / 2 = R_mu a / 2; each of the n^2
// chains along x ends in one element of each x face.
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using Catch::Matchers::WithinRel;
using namespace dem;

namespace {

constexpr int kN = 4;         // elements per edge
constexpr double kA = 1e-4;   // spacing [m]
constexpr double kEps = 1e-6;  // the stretch

// n^3 simple cubic lattice of spacing a (radius a/2), bonded to its 6 nearest neighbours.
SampleGeometry axial_lattice() {
  SampleGeometry g = testing::cubic_lattice(kN, kA);
  std::vector<BondPair> axial;
  for (const BondPair& b : g.bonds)
    if ((g.position[b.j] - g.position[b.i]).squaredNorm() < 1.5 * kA * kA) axial.push_back(b);
  g.bonds = axial;
  return g;
}

}  // namespace

TEST_CASE("probes: a stretched axial lattice gives the face lengths, forces and stress of its chains",
          "[probes]") {
  const Material glass = testing::glass();
  Engine e(axial_lattice(), {glass}, EngineSettings{});
  e.set_temperature(e.reference_temperature());
  REQUIRE(e.bonds().size() == 3u * kN * kN * (kN - 1));
  e.refresh_forces();

  // The chain force; l - l0 is a difference of numbers near a, so its relative round-off is
  // about 1e-16 / kEps: 1e-9 is a bound with margin.
  const double r_b = glass.R_mu * kA / 2;
  const double F = glass.E_mu_Pa * kPi * r_b * r_b * kEps;

  // At rest: the face sets' centres (n - 1) a apart, and no force beyond round-off (the
  // triads' rotations are identities to 1e-16: E S 1e-16 = F 1e-10).
  BoxProbe rest = probe_box(e);
  for (int a = 0; a < 3; ++a) {
    CHECK_THAT(rest.length[a], WithinRel((kN - 1) * kA, 1e-15));
    CHECK(rest.stress[a] == 0.0);
  }
  CHECK(max_element_force(e) < 1e-8 * F);
  CHECK(max_bond_force(e) < 1e-8 * F);

  ElementStore& el = e.mutable_elements();
  for (std::size_t k = 0; k < el.size(); ++k) el.position.x[k] *= 1.0 + kEps;
  e.refresh_forces();

  const BoxProbe p = probe_box(e);
  CHECK_THAT(p.length.x(), WithinRel((kN - 1) * kA * (1 + kEps), 1e-15));
  CHECK_THAT(p.length.y(), WithinRel((kN - 1) * kA, 1e-15));
  CHECK_THAT(p.force_minus.x(), WithinRel(kN * kN * F, 1e-9));   // pulled toward +x
  CHECK_THAT(p.force_plus.x(), WithinRel(-kN * kN * F, 1e-9));
  const double area = ((kN - 1) * kA) * ((kN - 1) * kA);         // L_y L_z, eq. (28)-(29)
  CHECK_THAT(p.stress.x(), WithinRel(kN * kN * F / area, 1e-9));
  // No bond turns and none along y or z changes length: the other faces carry nothing.
  CHECK(p.force_minus.y() == 0.0);
  CHECK(p.force_plus.z() == 0.0);
  CHECK(p.stress.y() == 0.0);
  CHECK(p.stress.z() == 0.0);
  // A face element has one x bond, an interior one two that cancel.
  CHECK_THAT(max_element_force(e), WithinRel(F, 1e-9));
  CHECK_THAT(max_bond_force(e), WithinRel(F, 1e-9));
}

TEST_CASE("probes: a phase's mean hydrostatic stress has no value (NaN) when the phase has no element, and its core "
          "leaves out the rim",
          "[probes]") {
  SampleGeometry g = axial_lattice();
  Engine one(g, {testing::glass()}, EngineSettings{});
  one.set_temperature(one.reference_temperature() - 100);  // a free cooling: every bond short
  one.refresh_forces();
  CHECK(std::isnan(mean_hydrostatic_stress(one, Phase::inclusion)));
  CHECK(std::isnan(mean_core_hydrostatic_stress(one, Phase::inclusion)));
  // The lattice cooled without moving is in tension everywhere (the beams' free lengths are
  // shorter than their chords).
  CHECK(mean_hydrostatic_stress(one, Phase::matrix) > 0.0);
  CHECK(mean_core_hydrostatic_stress(one, Phase::matrix) == mean_hydrostatic_stress(one, Phase::matrix));

  // One inclusion element in the middle: the matrix elements bonded to it form the rim, which
  // the core mean leaves out.
  const Index centre = static_cast<Index>((1 * kN + 1) * kN + 1);
  g.phase[centre] = Phase::inclusion;
  Material alumina = testing::glass();
  alumina.name = "inclusion";
  Engine two(g, {testing::glass(), alumina}, EngineSettings{});
  two.set_temperature(two.reference_temperature() - 100);
  two.refresh_forces();
  CHECK(std::isnan(mean_core_hydrostatic_stress(two, Phase::inclusion)));  // its one element is rim
  CHECK(mean_hydrostatic_stress(two, Phase::inclusion) != 0.0);
  const double all = mean_hydrostatic_stress(two, Phase::matrix);
  const double core = mean_core_hydrostatic_stress(two, Phase::matrix);
  CHECK(core > 0.0);
  CHECK(all > 0.0);
}

// The virtual tensile test (virtual_tests/) on the same lattice: loaded slowly, each chain of
// n - 1 bonds in series is stretched uniformly, so sigma_xx / eps_xx is the chains' stiffness,
// E_M = n^2 E_mu pi r_b^2 / ((n - 1) a)^2 (eq. 31 on eq. 16), and the lateral faces, bonded to
// nothing that turns, do not move (nu_M = 0).
TEST_CASE("tensile test: an axial lattice has the modulus of its chains and no lateral contraction",
          "[probes][virtual_tests]") {
  const Material glass = testing::glass();
  EngineSettings s;
  s.integrator.local_damping = 0.3;  // as the scenarios' tests
  Engine e(axial_lattice(), {glass}, s);
  e.set_temperature(e.reference_temperature());
  e.refresh_forces();
  TensileStage t;
  t.frozen = true;
  const TensileResult r = run_tensile(e, t);
  const double r_b = glass.R_mu * kA / 2;
  const double E_chains = kN * kN * glass.E_mu_Pa * kPi * r_b * r_b / (((kN - 1) * kA) * ((kN - 1) * kA));
  INFO("E_M " << r.E_M_Pa << " Pa, fit " << r.E_M_fit_Pa << " Pa, chains " << E_chains << " Pa, nu_M " << r.nu_M);
  CHECK(r.strain_xx >= t.max_strain);
  // Within 0.2 %: the faces move 2e-11 m per iteration, 6.7e-4 of the final strain (3e-4 m
  // apart, to 2e-4), and the interior elements lag the faces by a few iterations (a wave
  // crosses a bond in about one), so the chains' strain trails the faces' by about 2e-3 at most.
  CHECK_THAT(r.E_M_Pa, WithinRel(E_chains, 2e-3));
  CHECK_THAT(r.E_M_fit_Pa, WithinRel(E_chains, 2e-3));
  CHECK(std::fabs(r.nu_M) < 1e-6);
}
