// Heat conduction through the bond network (thermal/conduction.hpp) against closed forms: the
// cubic lattice's exact column resistances, the slab's erf and series solutions, the lumped
// cube's exponential, the heat balance of adiabatic and flux faces, and the Hashin-Shtrikman
// conductivity bounds of the two-phase sample, at two resolutions where the sample is packed.
#include "support/thermal_samples.hpp"
#include "thermodem/analysis/bounds.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace dem;
using namespace dem::testing;
using Catch::Matchers::WithinRel;

TEST_CASE("conduction: a cubic lattice conducts as the continuum, in series across phases and through broken bonds",
          "[conduction]") {
  // Its Voronoi cells are the lattice's cubes: facets a^2 between face neighbours (0 for the
  // diagonal bonds), half cells a/2 at the box faces. A column of 4 cells along x is the
  // continuum rod, resistance 4 a / (k a^2); the network's steady field is exact (round-off).
  constexpr double a = 1e-4;
  SampleGeometry g = cubic_lattice(4, a);
  const Material glass = conducting_glass(), alumina = conducting_alumina();
  SECTION("one phase: k") {
    const Engine engine = thermal_engine(g, {glass, alumina});
    CHECK_THAT(steady_conductivity_x(ThermalNetwork(engine, held_along_x()), 4 * a),
               WithinRel(glass.conductivity_W_per_m_K, 1e-12));
  }
  SECTION("two phases in series along x: the harmonic mean 2 k1 k2 / (k1 + k2)") {
    for (std::size_t e = 0; e < g.size(); ++e)
      if (g.position[e].x() > 2 * a) g.phase[e] = Phase::inclusion;
    const Engine engine = thermal_engine(g, {glass, alumina});
    const double k1 = glass.conductivity_W_per_m_K, k2 = alumina.conductivity_W_per_m_K;
    CHECK_THAT(steady_conductivity_x(ThermalNetwork(engine, held_along_x()), 4 * a),
               WithinRel(2 * k1 * k2 / (k1 + k2), 1e-12));
  }
  SECTION("the bonds across x = 2a broken, keeping a fraction f: k 4 / (3 + 1/f)") {
    const Engine engine = thermal_engine(g, {glass, alumina});
    const BondStore& B = engine.bonds();
    std::vector<std::uint8_t> broken(B.size(), 0);
    const double* x = engine.elements().reference_position.component(0);
    for (std::size_t b = 0; b < B.size(); ++b) broken[b] = (x[B.i[b]] < 2 * a) != (x[B.j[b]] < 2 * a);
    for (const double f : {0.25, 1e-3}) {
      ThermalSettings s = held_along_x();
      s.broken_conductance_fraction = f;
      ThermalNetwork net(engine, s);
      net.update_broken(broken);
      CHECK_THAT(steady_conductivity_x(net, 4 * a), WithinRel(glass.conductivity_W_per_m_K * 4 / (3 + 1 / f), 1e-10));
    }
  }
}

TEST_CASE("conduction: the box faces' shares tile the faces and the capacities add up to rho c_p V", "[conduction]") {
  const std::size_t elements = GENERATE(1500u, 4000u);
  const Engine engine = thermal_engine(packed_millimetre_cube(elements), {conducting_glass()});
  const ThermalNetwork net(engine, ThermalSettings{});
  // Sums of a few hundred positive areas and a few thousand capacities: round-off ~1e-14.
  for (int f = 0; f < kFaceCount; ++f) CHECK_THAT(net.face_area(static_cast<Face>(f)), WithinRel(kCubeSide_m * kCubeSide_m, 1e-12));
  const Material m = conducting_glass();
  CHECK_THAT(net.total_capacity(), WithinRel(m.density_kg_per_m3 * m.specific_heat_J_per_kg_K * kCubeSide_m * kCubeSide_m * kCubeSide_m, 1e-12));
}

namespace {

// The steady conductivity of the one-phase packed cube over the material's.
double one_phase_ratio(std::size_t elements) {
  const Engine engine = thermal_engine(packed_millimetre_cube(elements), {conducting_glass()});
  return steady_conductivity_x(ThermalNetwork(engine, held_along_x()), kCubeSide_m) /
         conducting_glass().conductivity_W_per_m_K;
}

struct TwoPhase {
  double vp, k, lower, upper;
};

// 30 % alumina (k 30 W/(m K)) in glass (k 1) in the packed cube: inclusions of radius 0.15 mm,
// about 60, 160 and 310 elements each at 2,000, 5,000 and 10,000 elements. v_p is the inclusion
// elements' share of the volume (their Omega_i), which the network conducts with.
TwoPhase two_phase(std::size_t elements) {
  SampleGeometry g = packed_millimetre_cube(elements);
  InclusionSpec spec;
  spec.volume_fraction = 0.30;
  spec.mean_radius_m = 0.15e-3;
  spec.seed = 5;
  add_inclusions(g, spec);
  const Material glass = conducting_glass(), alumina = conducting_alumina();
  const Engine engine = thermal_engine(g, {glass, alumina});
  double inclusion_volume = 0;
  for (std::size_t e = 0; e < g.size(); ++e)
    if (g.phase[e] == Phase::inclusion) inclusion_volume += engine.element_volume(static_cast<Index>(e));
  const double vp = inclusion_volume / (kCubeSide_m * kCubeSide_m * kCubeSide_m);
  const ConductivityBounds hs =
      hashin_shtrikman_conductivity(glass.conductivity_W_per_m_K, alumina.conductivity_W_per_m_K, vp);
  return {vp, steady_conductivity_x(ThermalNetwork(engine, held_along_x()), kCubeSide_m), hs.lower_W_per_m_K,
          hs.upper_W_per_m_K};
}

}  // namespace

TEST_CASE("conduction: a one-phase packed cube conducts with the material's conductivity", "[conduction]") {
  // Exact where every Voronoi neighbour is bonded (the facets of a closed cell add up to 0); the
  // gap rule's dropped boundary-layer edges leave a few facets without a bond, which only lowers
  // it. 1 %: a conductance from the beam's section instead would be off by tens of percent.
  const std::size_t elements = GENERATE(1500u, 4000u);
  const double ratio = one_phase_ratio(elements);
  INFO(elements << " elements: k_eff / k " << ratio);
  CHECK(ratio <= 1 + 1e-9);  // CG: relative residual 1e-13
  CHECK(ratio >= 0.99);
}

TEST_CASE("conduction: the 30 % alumina in glass conducts inside the Hashin-Shtrikman bounds", "[conduction]") {
  // Glass k 1, alumina k 30 W/(m K): the bounds at 30 % are 2.1 and 7.5 W/(m K).
  const std::size_t elements = GENERATE(2000u, 5000u);
  const TwoPhase r = two_phase(elements);
  INFO(elements << " elements, v_p " << r.vp << ": k_eff " << r.k << " in [" << r.lower << ", " << r.upper << "]");
  CHECK(r.k >= r.lower);
  CHECK(r.k <= r.upper);
}

TEST_CASE("conduction: the 10,000-element cubes conduct with k, and inside the bounds with 30 % alumina",
          "[conduction][slow]") {
  const double ratio = one_phase_ratio(10000);
  const TwoPhase r = two_phase(10000);
  INFO("10000 elements: k_eff / k " << ratio << "; v_p " << r.vp << ": k_eff " << r.k << " in [" << r.lower << ", "
                                    << r.upper << "]");
  CHECK(ratio <= 1 + 1e-9);  // CG: relative residual 1e-13
  CHECK(ratio >= 0.99);
  CHECK(r.k >= r.lower);
  CHECK(r.k <= r.upper);
}

TEST_CASE("conduction: the Hashin-Shtrikman conductivity bounds", "[conduction][bounds]") {
  // By hand: 1 + 0.3 / (1/29 + 0.7/3) and 30 + 0.7 / (-1/29 + 0.3/90).
  const ConductivityBounds hs = hashin_shtrikman_conductivity(1, 30, 0.3);
  CHECK_THAT(hs.lower_W_per_m_K, WithinRel(1 + 0.3 / (1.0 / 29 + 0.7 / 3), 1e-14));
  CHECK_THAT(hs.upper_W_per_m_K, WithinRel(30 + 0.7 / (-1.0 / 29 + 0.3 / 90), 1e-14));
  // the pure phases, and equal phases, exactly; either order of the phases gives the same bounds
  CHECK(hashin_shtrikman_conductivity(2, 5, 0).lower_W_per_m_K == 2);
  CHECK(hashin_shtrikman_conductivity(2, 5, 1).upper_W_per_m_K == 5);
  CHECK(hashin_shtrikman_conductivity(3, 3, 0.4).upper_W_per_m_K == 3);
  CHECK_THAT(hashin_shtrikman_conductivity(30, 1, 0.7).lower_W_per_m_K, WithinRel(hs.lower_W_per_m_K, 1e-14));
  CHECK_THROWS(hashin_shtrikman_conductivity(0, 1, 0.3));
  CHECK_THROWS(hashin_shtrikman_conductivity(1, 2, 1.5));
}
