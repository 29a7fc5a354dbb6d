// The nonlocal failure rule (failure/nonlocal_stress.hpp): its neighbour lists against a brute-force
// search, the average of a uniform field everywhere and of a linear one at interior elements, the
// paper's rule recovered below the nearest spacing, and the same bits on any thread count and
// after a checkpoint.
#include "support/engine_compare.hpp"
#include "support/lattice.hpp"
#include "support/small_sample.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/failure/nonlocal_stress.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

using namespace dem;
using dem::testing::check_same_state;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// The shared 1,500-element sample (1 mm cube) with the elements within 0.3 mm of its centre made
// inclusions: two phases, each averaged apart.
const SampleGeometry& two_phase_sample() {
  static const SampleGeometry g = [] {
    SampleGeometry s = testing::small_packed_sample();
    const Vec3 c = 0.5 * (s.box_min + s.box_max);
    for (std::size_t k = 0; k < s.size(); ++k)
      if ((s.position[k] - c).norm() < 0.3e-3) s.phase[k] = Phase::inclusion;
    return s;
  }();
  return g;
}

// The sample's mean element spacing: the cube root of the volume per element [m].
double spacing(const SampleGeometry& g) { return std::cbrt((g.box_max - g.box_min).prod() / g.size()); }

// The materials of testing::cracking_inclusion_engine on the packed sample: glass breaking at
// sigma_f_Pa around a stiffer inclusion of low expansion, bonded at 723.15 K, damping 0.3; `rule`
// with radius `l`, on `threads` threads.
Engine two_phase_engine(double sigma_f_Pa, FailureRule rule, double l, int threads) {
  EngineSettings s;
  s.integrator.local_damping = 0.3;
  s.reference_temperature_K = 723.15;
  s.threads = threads;
  s.failure_rule = rule;
  s.nonlocal_radius_m = l;
  return Engine(two_phase_sample(), testing::cracking_inclusion_engine(sigma_f_Pa).materials(), s);
}

// Cools by 1 K per iteration for `iterations` iterations.
void cool(Engine& e, int iterations) {
  for (int k = 0; k < iterations; ++k) {
    e.set_temperature(e.temperature() - 1.0);
    e.iterate();
  }
}

std::vector<double> volumes(const Engine& e) {
  std::vector<double> v(e.elements().size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = e.element_volume(static_cast<Index>(k));
  return v;
}

constexpr double kSigmaF = 3e7;  // cracks the packed sample within the first 400 K of cooling

}  // namespace

TEST_CASE("nonlocal neighbour lists and weights match a brute-force search", "[failure][nonlocal]") {
  const Engine e = two_phase_engine(kSigmaF, FailureRule::paper, 0, 1);
  const ElementStore& el = e.elements();
  const std::vector<double> vol = volumes(e);
  const double l = 2.5 * spacing(two_phase_sample());
  const NonlocalWeights w = nonlocal_weights(el.reference_position, el.phase, vol, l);
  const std::size_t n = el.size();
  REQUIRE(w.size() == n);
  std::size_t pairs = 0, crossing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Brute force: every element of i's phase within l, i first, then ascending.
    std::vector<Index> near{static_cast<Index>(i)};
    for (std::size_t j = 0; j < n; ++j) {
      const double r2 = (el.reference_position.get(j) - el.reference_position.get(i)).squaredNorm();
      if (j == i || !(r2 < l * l)) continue;
      if (el.phase[j] == el.phase[i])
        near.push_back(static_cast<Index>(j));
      else
        ++crossing;
    }
    const std::vector<Index> got(w.neighbour.begin() + w.offset[i], w.neighbour.begin() + w.offset[i + 1]);
    INFO("element " << i);
    REQUIRE(got == near);
    double total = 0;
    for (Index j : near)
      total += bell_weight((el.reference_position.get(j) - el.reference_position.get(i)).squaredNorm(), l * l) * vol[j];
    double sum = 0;
    for (std::size_t k = 0; k < near.size(); ++k) {
      const double want =
          bell_weight((el.reference_position.get(near[k]) - el.reference_position.get(i)).squaredNorm(), l * l) *
          vol[near[k]] / total;
      const double have = w.weight[w.offset[i] + k];
      CHECK(std::fabs(have - want) <= 4 * kEps * want);  // the same operations: a few roundings at most
      CHECK(have > 0);
      sum += have;
    }
    CHECK(std::fabs(sum - 1.0) <= 2.0 * near.size() * kEps);
    pairs += near.size();
  }
  CHECK(crossing > 0);                 // the inclusion's surface: pairs of different phases left out
  CHECK(pairs > 30 * n);               // about 4/3 pi 2.5^3 = 65 per element in the bulk, fewer at faces
  CHECK_THROWS_WITH(nonlocal_weights(el.reference_position, el.phase, vol, 0.0), Catch::Contains("radius"));
  CHECK_THROWS_WITH(nonlocal_weights(el.reference_position, el.phase, vol, std::nan("")), Catch::Contains("radius"));
}

TEST_CASE("the nonlocal average reproduces a uniform field everywhere, free faces included", "[failure][nonlocal]") {
  const Engine e = two_phase_engine(kSigmaF, FailureRule::paper, 0, 1);
  const ElementStore& el = e.elements();
  const NonlocalWeights w = nonlocal_weights(el.reference_position, el.phase, volumes(e), 3.0 * spacing(two_phase_sample()));
  const double c = 4.2e7;
  const std::vector<double> field(el.size(), c);
  for (std::size_t i = 0; i < el.size(); ++i) {
    const std::size_t k = w.offset[i + 1] - w.offset[i];
    // k products and sums, and weights that sum to 1 within 2 k eps: a few k eps in all.
    CHECK(std::fabs(w.average(static_cast<Index>(i), field.data()) - c) <= 4.0 * k * kEps * c);
  }
}

TEST_CASE("the nonlocal average reproduces a linear field at a lattice's interior elements", "[failure][nonlocal]") {
  // A 12^3 simple cubic lattice of equal volumes: an element whose ball of radius l holds only
  // lattice sites sees a neighbourhood symmetric about it, so sum_j a_ij (x_j - x_i) = 0.
  constexpr int kN = 12;
  constexpr double a = 1e-4, l = 2.6 * a;
  const SampleGeometry g = testing::cubic_lattice(kN, a);
  ElementStore el;
  el.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) el.reference_position.set(k, g.position[k]);
  const NonlocalWeights w = nonlocal_weights(el.reference_position, el.phase, std::vector<double>(g.size(), a * a * a), l);
  const Vec3 grad(1e12, -2e12, 3e12);  // [Pa/m]: 1 MPa per element spacing along x
  const double c = 5e7;
  std::vector<double> field(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) field[k] = c + grad.dot(g.position[k]);
  std::size_t interior = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec3& x = g.position[i];
    if (!((x.array() - 0.5 * a >= l).all() && (kN * a - 0.5 * a - x.array() >= l).all())) continue;
    ++interior;
    CHECK(w.offset[i + 1] - w.offset[i] == 81);  // the sites within 2.6 spacings: 1 + 6 + 12 + 8 + 6 + 24 + 24
    const double rounding = 4.0 * 81 * kEps * (c + grad.cwiseAbs().sum() * kN * a);
    CHECK(std::fabs(w.average(static_cast<Index>(i), field.data()) - field[i]) <= rounding);
  }
  CHECK(interior == 6 * 6 * 6);  // the sites 3 or more spacings from every face
}

TEST_CASE("a nonlocal radius below the nearest spacing is the paper's rule, bit for bit", "[failure][nonlocal]") {
  const SampleGeometry& g = two_phase_sample();
  double nearest = std::numeric_limits<double>::infinity();
  for (const BondPair& b : g.bonds) nearest = std::min(nearest, (g.position[b.i] - g.position[b.j]).norm());
  for (std::size_t i = 0; i < g.size(); ++i)  // unbonded pairs too
    for (std::size_t j = i + 1; j < g.size(); ++j) nearest = std::min(nearest, (g.position[i] - g.position[j]).norm());
  Engine paper = two_phase_engine(kSigmaF, FailureRule::paper, 0, 2);
  Engine local = two_phase_engine(kSigmaF, FailureRule::nonlocal, 0.99 * nearest, 2);
  const NonlocalWeights& w = local.nonlocal_stress().weights();
  for (std::size_t i = 0; i < g.size(); ++i) REQUIRE(w.alone(static_cast<Index>(i)));
  cool(paper, 400);
  cool(local, 400);
  REQUIRE(paper.broken_bonds() > 0);
  check_same_state(paper, local);
  for (std::size_t k = 0; k < paper.break_log().size(); ++k)
    CHECK(paper.break_log()[k].hydrostatic_Pa == local.break_log()[k].hydrostatic_Pa);
}

TEST_CASE("the nonlocal rule gives the same bits on 1 and 2 threads, and skips the quiet iterations",
          "[failure][nonlocal][determinism]") {
  const double l = 2.5 * spacing(two_phase_sample());
  Engine one = two_phase_engine(kSigmaF, FailureRule::nonlocal, l, 1);
  Engine two = two_phase_engine(kSigmaF, FailureRule::nonlocal, l, 2);
  cool(one, 400);
  cool(two, 400);
  REQUIRE(one.broken_bonds() > 0);
  check_same_state(one, two);
  const NonlocalStress& r = one.nonlocal_stress();
  CHECK(r.skipped_checks() > 0);   // the first iterations of the cooling: no stress near sigma_f
  CHECK(r.averaged_checks() > 0);
  CHECK(r.skipped_checks() + r.averaged_checks() == 400);
}

TEST_CASE("a nonlocal run resumed from a checkpoint continues bit for bit", "[failure][nonlocal][checkpoint]") {
  const double l = 2.5 * spacing(two_phase_sample());
  Engine whole = two_phase_engine(kSigmaF, FailureRule::nonlocal, l, 1);
  cool(whole, 250);
  const std::size_t broken_at_cut = whole.broken_bonds();
  const Checkpoint c = make_checkpoint(whole, StepperState{});
  const std::vector<std::byte> buf = serialize_checkpoint(c);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("thermodem-nonlocal-" + std::to_string(::getpid()) + ".h5");
  write_checkpoint(c, file);
  Engine from_buffer(deserialize_checkpoint(buf.data(), buf.size()).engine);
  Engine from_file(read_checkpoint(file).engine);
  std::filesystem::remove(file);
  for (Engine* e : {&from_buffer, &from_file}) {
    CHECK(e->failure_rule() == FailureRule::nonlocal);
    CHECK(e->nonlocal_stress().weights().neighbour == whole.nonlocal_stress().weights().neighbour);
  }
  cool(whole, 150);
  cool(from_buffer, 150);
  cool(from_file, 150);
  CHECK(whole.broken_bonds() > broken_at_cut);  // it broke bonds after the cut too
  check_same_state(whole, from_buffer);
  check_same_state(whole, from_file);
}

TEST_CASE("the nonlocal rule refuses a radius that is not > 0", "[failure][nonlocal]") {
  CHECK_THROWS_WITH(two_phase_engine(kSigmaF, FailureRule::nonlocal, 0, 1), Catch::Contains("radius"));
  CHECK_THROWS_WITH(two_phase_engine(kSigmaF, FailureRule::nonlocal, -1e-4, 1), Catch::Contains("radius"));
}
