// Bonds between the phases: matrix properties (the paper) or a series of two half-beams.
#include "support/lattice.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/engine/engine.hpp"

#include <catch2/catch.hpp>

using namespace dem;

namespace {

Engine pair_engine(InterfaceBonds rule, const Material& m, const Material& p) {
  EngineSettings s;
  s.interface_bonds = rule;
  return Engine(testing::bonded_pair(Phase::matrix, Phase::inclusion), {m, p}, s);
}

}  // namespace

TEST_CASE("interface bonds take matrix properties or the series of both halves", "[interface]") {
  const Material m = testing::glass();
  Material p = testing::glass();
  p.E_mu_Pa = 2.5603e13;
  p.R_mu = 0.1;
  p.alpha_mu_per_K = 7.6e-6;
  p.density_kg_per_m3 = 3970;
  // Axial stiffness E pi r^2 / l0 of each material's beam, r = R_mu * 5e-5 m, l0 = 1e-4 m.
  const double km = m.E_mu_Pa * dem::kPi * std::pow(m.R_mu * 5e-5, 2) / 1e-4;
  const double kp = p.E_mu_Pa * dem::kPi * std::pow(p.R_mu * 5e-5, 2) / 1e-4;
  const Engine a = pair_engine(InterfaceBonds::matrix, m, p);
  CHECK(a.bonds().type[0] == static_cast<std::uint8_t>(BondType::interface));
  const BondConstants ka = bond_constants(a.elements(), a.bonds(), 0);
  CHECK(ka.k_axial == Approx(km).epsilon(1e-12));
  CHECK(ka.alpha == m.alpha_mu_per_K);
  const Engine b = pair_engine(InterfaceBonds::series, m, p);
  // Two half-beams of stiffness 2 k each, end to end: 1 / k = 1 / (2 km) + 1 / (2 kp).
  const BondConstants kb = bond_constants(b.elements(), b.bonds(), 0);
  CHECK(kb.k_axial == Approx(1.0 / (0.5 / km + 0.5 / kp)).epsilon(1e-12));
  CHECK(kb.alpha == Approx(0.5 * (11.6e-6 + 7.6e-6)).epsilon(1e-12));
  CHECK(b.bonds().material[0] == 0);  // it breaks, and reports, as a matrix bond
}
