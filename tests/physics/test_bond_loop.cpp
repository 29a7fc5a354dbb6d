// The vectorised bond loop against the one-beam evaluator, bit for bit: every instruction set,
// one and two threads, intact and broken bonds, small twists (polynomial) and large ones (the
// exact fallback), a uniform offset and a per-bond one (a temperature field).
#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/bonds/cohesive_beam.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/integrator/integrator.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace dem;
using dem::testing::same_bits;

namespace {

// What the loop must write for bond b: the one-beam result, or exact zeros when broken.
BeamResult expected(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  if (bonds.broken[b]) return BeamResult{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
  const Index i = bonds.i[b], j = bonds.j[b];
  const BondConstants k = bond_constants(el, bonds, b);
  return cohesive_beam({el.position.get(i), el.position.get(j), el.orientation.get(i), el.orientation.get(j), k.frame0},
                       {k.l0 * (1.0 + k.alpha * bond_offset(bonds, b, dT)), k.k_axial, k.k_bend, k.k_twist});
}

// A result's ten numbers, for a bitwise comparison.
std::vector<double> values_of(const BeamResult& r) {
  return {r.force_j.x(),  r.force_j.y(),  r.force_j.z(),  r.torque_i.x(), r.torque_i.y(),
          r.torque_i.z(), r.torque_j.x(), r.torque_j.y(), r.torque_j.z(), r.virial};
}

// Moves each element of a lattice of spacing a by up to 1e-3 a per axis and turns it by up to
// 1e-3 rad per axis, drawing from rng: small strains and twists, every bond loaded.
void perturb(ElementStore& el, double a, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t e = 0; e < el.size(); ++e) {
    el.position.set(e, el.position.get(e) + 1e-3 * a * Vec3(u(rng), u(rng), u(rng)));
    el.orientation.set(e, rotate_by(Quat::Identity(), 1e-3 * Vec3(u(rng), u(rng), u(rng))));
  }
}

using Component = std::vector<double> Vec3Array::*;

// A copy of el whose force and torque sums hold -1, so that a sum the pass does not write shows.
ElementStore with_unwritten_sums(const ElementStore& el) {
  ElementStore out = el;
  for (Component c : {&Vec3Array::x, &Vec3Array::y, &Vec3Array::z}) {
    std::fill((out.force.*c).begin(), (out.force.*c).end(), -1.0);
    std::fill((out.torque.*c).begin(), (out.torque.*c).end(), -1.0);
  }
  return out;
}

// A pass's element sums (force, torque, virial) against the reference's, bit for bit.
void check_same_sums(const ElementStore& out, const std::vector<double>& virial, const ElementStore& ref,
                     const std::vector<double>& ref_virial) {
  for (Component c : {&Vec3Array::x, &Vec3Array::y, &Vec3Array::z}) {
    CHECK(same_bits(out.force.*c, ref.force.*c));
    CHECK(same_bits(out.torque.*c, ref.torque.*c));
  }
  CHECK(same_bits(virial, ref_virial));
}

}  // namespace

TEST_CASE("the vectorised bond loop gives the one-beam evaluator's bits on every ISA and thread count",
          "[bonds][determinism]") {
  const double a = 1e-4;
  // Half the lattice alumina-like, so that there are matrix, inclusion and interface bonds; with
  // the paper's rule (interface = matrix beam) and with series interface beams.
  SampleGeometry lattice = testing::cubic_lattice(12, a);
  for (std::size_t e = 0; e < lattice.size(); ++e)
    if (lattice.position[e].x() < 6 * a) lattice.phase[e] = Phase::inclusion;
  Material inclusion = testing::glass();
  inclusion.E_mu_Pa = 2.5e13;
  inclusion.alpha_mu_per_K = 7.6e-6;
  const auto rule = GENERATE(InterfaceBonds::matrix, InterfaceBonds::series);
  EngineSettings settings;
  settings.interface_bonds = rule;
  INFO("interface bonds " << (rule == InterfaceBonds::series ? "series" : "matrix"));
  Engine engine(lattice, {testing::glass(), inclusion}, settings);
  ElementStore el = engine.elements();
  BondStore bonds = engine.bonds();
  REQUIRE(std::count(bonds.type.begin(), bonds.type.end(), static_cast<std::uint8_t>(BondType::interface)) > 100);
  REQUIRE(bonds.size() >= 2 * static_cast<std::size_t>(kParallelMinimum));  // both threads get work

  // Displacements of 1e-3 a and rotations of 1e-3 rad: the polynomial's range...
  std::mt19937_64 rng(7);
  perturb(el, a, rng);
  // ... and a few elements turned by 0.3 to 3 rad, so that their bonds need the exact twist.
  std::size_t turned = 0;
  for (std::size_t e = 5; e < el.size(); e += 97, ++turned)
    el.orientation.set(e, rotate_by(Quat::Identity(), Vec3(0.3 * (1 + turned % 10), 0.2, -0.1)));
  for (std::size_t b = 3; b < bonds.size(); b += 11) bonds.broken[b] = 1;
  const double dT = -37.5;
  // And under a temperature field: each bond its own offset (the field lanes), -100 to 100 K.
  const bool field = GENERATE(false, true);
  INFO((field ? "per-bond offsets" : "uniform offset"));
  if (field) {
    std::uniform_real_distribution<double> offset(-100.0, 100.0);
    bonds.free_dT.resize(bonds.size());
    for (double& v : bonds.free_dT) v = offset(rng);
  }

  // The reference, and how many intact bonds lie outside the polynomial's range.
  BondResults ref;
  ref.resize(bonds.size());
  std::size_t outside = 0, one_differs = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const BeamResult r = expected(el, bonds, b, dT);
    const BeamResult one = bond_result(el, bonds, b, dT);  // the one-at-a-time form the pass's users call
    one_differs += !same_bits(values_of(one), values_of(r));
    ref.force_j.set(b, r.force_j);
    ref.torque_i.set(b, r.torque_i);
    ref.torque_j.set(b, r.torque_j);
    ref.virial[b] = r.virial;
    if (!bonds.broken[b]) {
      const Quat f0 = bond_constants(el, bonds, b).frame0;
      Quat rel = (el.orientation.get(bonds.i[b]) * f0).conjugate() * (el.orientation.get(bonds.j[b]) * f0);
      outside += !twist_polynomial_applies(rel.x() / rel.w());
    }
  }
  CHECK(one_differs == 0);
  INFO("intact bonds beyond the twist polynomial: " << outside);
  REQUIRE(outside >= 20);

  int isas = 0;
  for (Isa isa : {Isa::baseline, Isa::x86_64_v3, Isa::x86_64_v4}) {
    if (!isa_available(isa)) continue;
    ++isas;
    for (int threads : {1, 2}) {
      INFO(isa_name(isa) << ", " << threads << " thread(s)");
      BondResults out;
      evaluate_bonds(el, bonds, out, dT, threads, isa);
      for (Component c : {&Vec3Array::x, &Vec3Array::y, &Vec3Array::z}) {
        CHECK(same_bits(out.force_j.*c, ref.force_j.*c));
        CHECK(same_bits(out.torque_i.*c, ref.torque_i.*c));
        CHECK(same_bits(out.torque_j.*c, ref.torque_j.*c));
      }
      CHECK(same_bits(out.virial, ref.virial));
    }
  }
  CHECK(isas >= 1);
}

TEST_CASE("the blocked bond pass gives the two passes' bits on every team size, planning again on a change",
          "[bonds][determinism]") {
  // 16^3 elements: 32 blocks of the pass, and thread ranges that split blocks.
  const double a = 1e-4;
  Engine engine(testing::cubic_lattice(16, a), {testing::glass()}, EngineSettings{});
  ElementStore el = engine.elements();
  BondStore bonds = engine.bonds();
  const Adjacency adj = Adjacency::build(el.size(), bonds.i, bonds.j);
  REQUIRE(adj.first_bond.size() == el.size() + 1);
  std::mt19937_64 rng(3);
  perturb(el, a, rng);
  for (std::size_t b = 1; b < bonds.size(); b += 13) bonds.broken[b] = 1;
  const double dT = 12.0;

  ElementStore ref_el = el;
  BondResults ref_results;
  std::vector<double> ref_virial(el.size());
  evaluate_bonds(ref_el, bonds, ref_results, dT, 1);
  gather_bond_forces(ref_el, ref_results, adj, ref_virial.data(), 1);
  // One pass object through every team size and back, as an engine whose thread count changes
  // (each change plans again), and each size twice (the second pass reuses the plan). Thread
  // ranges of 4096 / 3 and 4096 / 5 elements cut blocks, and with 16 x 16 x 16 sites a bond's j
  // end lies up to 272 elements past its i end, so every range has elements that wait for the
  // barrier and bonds that reach into the next block.
  BondPass pass;
  ThreadTeam team;
  for (int threads : {1, 2, 3, 5, 2}) {
    for (int repeat = 0; repeat < 2; ++repeat) {
      INFO(threads << " thread(s), pass " << repeat);
      ElementStore out_el = with_unwritten_sums(el);
      std::vector<double> virial(el.size(), -1.0);
      pass.evaluate_and_gather(out_el, bonds, adj, virial.data(), dT, team, threads);
      check_same_sums(out_el, virial, ref_el, ref_virial);
    }
  }
  CHECK(pass.memory_bytes() > 0);
}

TEST_CASE("the bond pass falls back to the two passes for bonds not sorted by their i end", "[bonds][determinism]") {
  const double a = 1e-4;
  Engine engine(testing::cubic_lattice(8, a), {testing::glass()}, EngineSettings{});
  ElementStore el = engine.elements();
  const BondStore sorted = engine.bonds();
  std::mt19937_64 rng(5);
  perturb(el, a, rng);
  // The same bonds in reverse order: no longer sorted by i, so the adjacency has no first_bond.
  const std::size_t n = sorted.size();
  BondStore reversed = sorted;
  for (std::size_t b = 0; b < n; ++b) {
    reversed.i[b] = sorted.i[n - 1 - b];
    reversed.j[b] = sorted.j[n - 1 - b];
    reversed.type[b] = sorted.type[n - 1 - b];
    reversed.material[b] = sorted.material[n - 1 - b];
    reversed.broken[b] = (n - 1 - b) % 11 == 3;  // some broken, the same bonds in both orders
  }
  BondStore sorted_broken = sorted;
  for (std::size_t b = 0; b < n; ++b) sorted_broken.broken[b] = b % 11 == 3;
  derive_bond_geometry(el, reversed);
  const Adjacency adj = Adjacency::build(el.size(), reversed.i, reversed.j);
  REQUIRE(adj.first_bond.empty());
  const double dT = -40.0;

  // The two passes on the reversed bonds: what the fallback must give, bit for bit.
  ElementStore ref_el = el;
  BondResults results;
  std::vector<double> ref_virial(el.size());
  evaluate_bonds(ref_el, reversed, results, dT, 1);
  gather_bond_forces(ref_el, results, adj, ref_virial.data(), 1);
  // The blocked pass on the sorted bonds: the same sums in another order, so the same to rounding.
  ElementStore sorted_el = el;
  std::vector<double> sorted_virial(el.size());
  ThreadTeam team;
  BondPass().evaluate_and_gather(sorted_el, sorted_broken, Adjacency::build(el.size(), sorted.i, sorted.j),
                                 sorted_virial.data(), dT, team, 1);
  double force_scale = 0, torque_scale = 0, virial_scale = 0;
  for (std::size_t e = 0; e < el.size(); ++e) {
    force_scale = std::max(force_scale, sorted_el.force.get(e).norm());
    torque_scale = std::max(torque_scale, sorted_el.torque.get(e).norm());
    virial_scale = std::max(virial_scale, std::fabs(sorted_virial[e]));
  }
  REQUIRE(force_scale > 0);
  REQUIRE(torque_scale > 0);

  BondPass pass;
  for (int threads : {1, 2, 1}) {
    INFO(threads << " thread(s)");
    ElementStore out_el = with_unwritten_sums(el);
    std::vector<double> virial(el.size(), -1.0);
    pass.evaluate_and_gather(out_el, reversed, adj, virial.data(), dT, team, threads);
    check_same_sums(out_el, virial, ref_el, ref_virial);
    // About 14 terms per sum, each rounded once in either order: 1e-13 of the largest is far
    // above their rounding (14 x 1.1e-16) and far below any wrong term.
    double df = 0, dt = 0, dw = 0;
    for (std::size_t e = 0; e < el.size(); ++e) {
      df = std::max(df, (out_el.force.get(e) - sorted_el.force.get(e)).norm());
      dt = std::max(dt, (out_el.torque.get(e) - sorted_el.torque.get(e)).norm());
      dw = std::max(dw, std::fabs(virial[e] - sorted_virial[e]));
    }
    CHECK(df <= 1e-13 * force_scale);
    CHECK(dt <= 1e-13 * torque_scale);
    CHECK(dw <= 1e-13 * virial_scale);
  }
}

TEST_CASE("THERMODEM_ISA picks the loops' instruction set, and a bad value is refused with the choices",
          "[bond_loop]") {
  CHECK(isa_from_setting(nullptr) == widest_isa());
  CHECK(isa_from_setting("") == widest_isa());
  CHECK(isa_from_setting("x86-64") == Isa::baseline);
  CHECK(isa_from_setting("baseline") == Isa::baseline);
  if (isa_available(Isa::x86_64_v3))
    CHECK(isa_from_setting("x86-64-v3") == Isa::x86_64_v3);
  if (isa_available(Isa::x86_64_v4))
    CHECK(isa_from_setting("x86-64-v4") == Isa::x86_64_v4);
  else
    CHECK_THROWS_WITH(isa_from_setting("x86-64-v4"), Catch::Contains("this CPU lacks"));
  CHECK_THROWS_WITH(isa_from_setting("avx512"),
                    Catch::Contains("THERMODEM_ISA is 'avx512'") && Catch::Contains("x86-64-v4, x86-64-v3, x86-64 or baseline"));
}
