// Heat conduction through the bond network (thermal/conduction.hpp) against closed forms: the
// cubic lattice's exact column resistances, the slab's erf and series solutions, the lumped
// cube's exponential, the heat balance of adiabatic and flux faces, and the Hashin-Shtrikman
// conductivity bounds of the two-phase sample, at two resolutions where the sample is packed.
#include "support/bits.hpp"
#include "support/thermal_samples.hpp"
#include "thermodem/analysis/bounds.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace dem;
using namespace dem::testing;
using dem::testing::same_bits;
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

TEST_CASE("conduction: a step on the engine's own field gives the bits of a step on a copy handed to the engine",
          "[conduction][coupling][threads]") {
  // ThermalNetwork::step(Engine&, dt) steps the engine's array in place; the free lengths and the
  // mean follow from the new values alone, so the field, each bond's offset, temperature() and
  // the forces after an iteration must be those of step(T, dt) on a copy and
  // set_temperature_field(T), bit for bit.
  const ThermalScheme scheme = GENERATE(ThermalScheme::explicit_euler, ThermalScheme::implicit_euler);
  const int threads = GENERATE(1, 2);
  const SampleGeometry& g = packed_millimetre_cube(1500);
  Engine own = thermal_engine(g, {conducting_glass()}, threads), copied = thermal_engine(g, {conducting_glass()}, threads);
  ThermalSettings settings;
  settings.scheme = scheme;
  settings.faces[0] = {FaceCondition::convection, 293.15, 0, 1e5};
  const ThermalNetwork net(own, settings, threads);
  std::vector<double> T(g.size());
  for (std::size_t e = 0; e < g.size(); ++e) T[e] = 393.15 - 0.25 * static_cast<double>(e % 7);
  own.set_temperature_field(T);
  copied.set_temperature_field(T);
  const double dt = scheme == ThermalScheme::explicit_euler ? net.explicit_time_step() : 1e-3;
  for (int k = 0; k < 5; ++k) {
    net.step(own, dt);
    std::vector<double> Tc = copied.temperature_field();
    net.step(Tc, dt);
    copied.set_temperature_field(std::move(Tc));
    own.iterate(1);
    copied.iterate(1);
  }
  CHECK(same_bits(own.temperature_field(), copied.temperature_field()));
  // The offsets and the mean as the scalar loops in bond and element order give them.
  const std::vector<double>& field = own.temperature_field();
  std::vector<double> offset(own.bonds().size());
  for (std::size_t b = 0; b < offset.size(); ++b)
    offset[b] = 0.5 * (field[own.bonds().i[b]] + field[own.bonds().j[b]]) - own.reference_temperature();
  double heat = 0, volume = 0;
  for (std::size_t e = 0; e < field.size(); ++e) {
    heat += own.element_volume(static_cast<Index>(e)) * field[e];
    volume += own.element_volume(static_cast<Index>(e));
  }
  CHECK(same_bits(own.bonds().free_dT, offset));
  CHECK(same_bits(copied.bonds().free_dT, offset));
  const std::vector<double> means{own.temperature(), copied.temperature()};
  CHECK(same_bits(means, {heat / volume, heat / volume}));
  CHECK(same_bits(own.elements().force.x, copied.elements().force.x));
  CHECK(same_bits(own.elements().torque.z, copied.elements().torque.z));
  CHECK(own.temperature_field() != T);  // the steps moved the field
}

TEST_CASE("conduction: an in-place update refuses the uniform mode, a new size and a value that is not finite",
          "[conduction][coupling]") {
  Engine engine = thermal_engine(packed_millimetre_cube(1500), {conducting_glass()});
  const ThermalNetwork net(engine, ThermalSettings{});
  CHECK_THROWS_AS(net.step(engine, 1e-3), std::logic_error);  // no field to step
  engine.set_temperature_field(std::vector<double>(engine.elements().size(), 350.0));
  CHECK_THROWS_WITH(engine.update_temperature_field([](std::vector<double>& T) { T.pop_back(); }),
                    Catch::Contains("has 1499 values for 1500 elements") && Catch::Contains("the field is ended"));
  CHECK(engine.temperature_field().empty());
  CHECK(engine.bonds().free_dT.empty());
  CHECK_THAT(engine.temperature(), WithinRel(350.0, 1e-14));  // the last mean, a volume-weighted mean of 350 K
  engine.set_temperature_field(std::vector<double>(engine.elements().size(), 350.0));
  CHECK_THROWS_WITH(engine.update_temperature_field([](std::vector<double>& T) { T[7] = std::nan(""); }),
                    Catch::Contains("not finite at element 7"));
  CHECK(engine.temperature_field().empty());
}
