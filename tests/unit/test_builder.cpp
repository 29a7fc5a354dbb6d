// Sample builder (paper section 4.3): packing, Delaunay bonds, face sets, Hilbert order.
#include <catch2/catch.hpp>

#include "thermodem/analysis/fabric.hpp"
#include "thermodem/core/cell_grid.hpp"
#include "thermodem/builder/delaunay_bonds.hpp"
#include "thermodem/builder/packing.hpp"
#include "thermodem/builder/relaxation.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/builder/space_filling_curve.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace dem;

namespace {

// The spec of the small test sample (~1,500 elements), packed periodically (the default). With
// walls, a box only ~22 mean radii wide loses much density along them, so phi = 0.60 would jam
// the bulk (max overlap ~2 %): the small samples use a slightly lower solid fraction.
PackingSpec small_spec(std::uint64_t seed = 7) {
  PackingSpec spec;
  spec.elements = 1500;
  spec.box_side_m = 1.0e-3;
  spec.solid_fraction = 0.58;
  spec.seed = seed;
  return spec;
}
PackingSpec small_walls_spec() {
  PackingSpec spec = small_spec();
  spec.boundary = PackingBoundary::walls;
  return spec;
}

// Built once and shared by the test cases below.
const SampleGeometry& small_sample() {
  static const SampleGeometry s = build_sample(small_spec());
  return s;
}
const SampleGeometry& small_walls_sample() {
  static const SampleGeometry s = build_sample(small_walls_spec());
  return s;
}

// Radii within the spec's distribution; with walls every sphere inside the box, periodic every
// centre inside it; little overlap, the target solid fraction, a sane and isotropic network.
void check_small_sample(const SampleGeometry& s, const PackingSpec& spec) {
  REQUIRE(s.size() == spec.elements);
  REQUIRE(s.radius.size() == s.size());
  REQUIRE(s.phase.size() == s.size());
  CHECK(s.seed == spec.seed);
  CHECK_FALSE(s.provenance.empty());
  const double r_mean = builder::nominal_mean_radius(spec);
  const double eps = 1e-12 * spec.box_side_m;
  const bool walls = spec.boundary == PackingBoundary::walls;
  for (std::size_t k = 0; k < s.size(); ++k) {
    INFO("element " << k);
    REQUIRE(s.radius[k] >= r_mean * (1 - spec.radius_range / 2) * (1 - 1e-12));
    REQUIRE(s.radius[k] <= r_mean * (1 + spec.radius_range / 2) * (1 + 1e-12));
    const double reach = walls ? s.radius[k] : 0.0;
    for (int a = 0; a < 3; ++a) {
      REQUIRE(s.position[k][a] - reach >= s.box_min[a] - eps);
      REQUIRE(s.position[k][a] + reach <= s.box_max[a] + eps);
    }
  }
  const SampleStats st = compute_stats(s);
  CHECK(st.max_overlap_ratio < 0.011);
  CHECK(st.solid_fraction == Approx(spec.solid_fraction).margin(0.015));
  CHECK(st.coordination > 12.0);
  CHECK(st.coordination < 14.5);
  CHECK(st.min_element_bonds >= 4);
  for (const double e : st.fabric_eigenvalues) CHECK(e == Approx(1.0 / 3.0).margin(0.02));
}

// f() run with another OpenMP thread count than the current one (1 if it is above 1, else 2),
// which is then restored: for the thread-independence checks.
template <class F>
auto with_other_thread_count(F&& f) {
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(threads > 1 ? 1 : 2);
  auto result = f();
  omp_set_num_threads(threads);
  return result;
#else
  return f();
#endif
}

// Median of |i - j| over bonds.
double median_index_span(const std::vector<BondPair>& bonds) {
  std::vector<double> d;
  for (const BondPair& b : bonds) d.push_back(std::abs(double(b.j) - double(b.i)));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// Exact equality of two samples.
bool same_sample(const SampleGeometry& a, const SampleGeometry& b) {
  if (a.size() != b.size() || a.bonds.size() != b.bonds.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a.position[k] != b.position[k] || a.radius[k] != b.radius[k]) return false;
  for (std::size_t k = 0; k < a.bonds.size(); ++k)
    if (a.bonds[k].i != b.bonds[k].i || a.bonds[k].j != b.bonds[k].j) return false;
  return a.faces == b.faces;
}

}  // namespace

TEST_CASE("uniform01 maps a draw into the half-open unit interval", "[builder]") {
  std::mt19937_64 rng(3);
  double lo = 1, hi = 0;
  for (int k = 0; k < 100000; ++k) {
    const double u = builder::uniform01(rng);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(lo >= 0.0);
  CHECK(lo < 1e-3);
  CHECK(hi < 1.0);
  CHECK(hi > 1 - 1e-3);
}

TEST_CASE("Hilbert keys visit a 8x8x8 grid cell by cell", "[builder][hilbert]") {
  std::vector<std::pair<std::uint64_t, std::array<int, 3>>> cells;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) cells.push_back({hilbert_key(x, y, z, 3), {x, y, z}});
  std::sort(cells.begin(), cells.end());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    REQUIRE(cells[k].first == k);  // a bijection onto 0 .. 511
    if (k == 0) continue;
    int step = 0;
    for (int a = 0; a < 3; ++a) step += std::abs(cells[k].second[a] - cells[k - 1].second[a]);
    REQUIRE(step == 1);  // consecutive keys are face neighbours
  }
  CHECK(cells.front().second == std::array<int, 3>{0, 0, 0});
}

TEST_CASE("nominal mean radius gives the target solid fraction", "[builder]") {
  PackingSpec spec;
  const double r = builder::nominal_mean_radius(spec);
  const double h = spec.radius_range / 2;
  const double phi = spec.elements * 4.0 / 3.0 * dem::kPi * r * r * r * (1 + h * h) /
                     std::pow(spec.box_side_m, 3);
  CHECK(phi == Approx(spec.solid_fraction).epsilon(1e-12));
}

TEST_CASE("Delaunay bonds: gap rule and min_bonds safeguard", "[builder][delaunay]") {
  // A touching tetrahedron and one point far above it.
  const std::vector<Vec3> pos = {{0, 0, 0}, {2, 0, 0}, {1, std::sqrt(3.0), 0},
                                 {1, std::sqrt(3.0) / 3, std::sqrt(8.0 / 3)}, {1, 0.6, 30}};
  const std::vector<double> rad(5, 1.0);
  const std::vector<BondPair> raw = builder::delaunay_edges(pos);
  REQUIRE(raw.size() >= 9);
  CHECK(std::is_sorted(raw.begin(), raw.end(), [](const BondPair& a, const BondPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  }));
  const auto degree_of = [](const std::vector<BondPair>& bonds, Index v) {
    return std::count_if(bonds.begin(), bonds.end(),
                         [&](const BondPair& b) { return b.i == v || b.j == v; });
  };
  builder::BondRule rule;
  rule.min_bonds = 0;
  builder::BondSelection sel = builder::select_bonds(pos, rad, rule);
  CHECK(sel.delaunay_edges == raw.size());
  CHECK(sel.bonds.size() == 6);  // the far point loses all its edges
  CHECK(degree_of(sel.bonds, 4) == 0);
  rule.min_bonds = 2;
  sel = builder::select_bonds(pos, rad, rule);
  CHECK(degree_of(sel.bonds, 4) == 2);
  CHECK(sel.restored_edges == 2);
  CHECK(sel.dropped_edges == raw.size() - 8);
}

TEST_CASE("compute_stats on a hand-made sample", "[builder]") {
  SampleGeometry s;
  s.box_min = Vec3::Zero();
  s.box_max = Vec3::Constant(10.0);
  s.position = {{2, 5, 5}, {3.8, 5, 5}, {2, 7, 5}};
  s.radius = {1.0, 1.0, 1.0};
  s.bonds = {{0, 1}, {0, 2}};
  const SampleStats st = compute_stats(s);
  CHECK(st.coordination == Approx(4.0 / 3.0));
  CHECK(st.mean_radius_m == Approx(1.0));
  CHECK(st.solid_fraction == Approx(3 * 4.0 / 3.0 * dem::kPi / 1000.0));
  CHECK(st.max_overlap_ratio == Approx(0.2));
  CHECK(st.min_element_bonds == 1);
  CHECK(st.fabric_eigenvalues[0] == Approx(0.0).margin(1e-12));
  CHECK(st.fabric_eigenvalues[1] == Approx(0.5));
  CHECK(st.fabric_eigenvalues[2] == Approx(0.5));
}

TEST_CASE("small sample: centres inside the box with little overlap and a sane network", "[builder]") {
  check_small_sample(small_sample(), small_spec());
}

TEST_CASE("small sample packed against walls: inside the box with little overlap and a sane network",
          "[builder]") {
  check_small_sample(small_walls_sample(), small_walls_spec());
  const std::string& prov = small_walls_sample().provenance;
  CHECK(prov.find("boundary=walls") != std::string::npos);
  CHECK(small_sample().provenance.find("boundary=periodic") != std::string::npos);
}

// The point of the periodic packing: its bulk (the elements more than 2 mean radii from every
// face) has the target solid fraction and the same coordination at every size, where the walls
// leave a small sample's bulk denser than a large one's (the walls' layers pack looser, and the
// whole box holds the target). Measured: periodic, interior solid fraction 0.595-0.608 over five
// 2,000-element seeds and 0.600 at 10,000 and 100,000 elements, interior coordination 14.45 +-
// 0.035 (2,000, five seeds), 14.46 (10,000), 14.50 (100,000); with walls the interior solid
// fraction is 0.655 at 2,000 elements and 0.607 at 1,000,000, the coordination 14.28 and 14.48.
TEST_CASE("periodic packing: the bulk density and coordination do not depend on the size", "[builder][slow]") {
  PackingSpec spec;
  spec.solid_fraction = 0.60;
  spec.elements = 1500;
  spec.box_side_m = 1.0e-3;
  spec.seed = 3;
  const SampleFabric small = sample_fabric(build_sample(spec));
  spec.elements = 6000;
  spec.box_side_m = 1.0e-3 * std::cbrt(4.0);  // the same element size
  const SampleFabric large = sample_fabric(build_sample(spec));
  INFO("interior solid fraction " << small.interior_solid_fraction << " (1,500) and "
       << large.interior_solid_fraction << " (6,000); interior coordination " << small.interior_coordination
       << " and " << large.interior_coordination);
  // Sampling noise: about +-0.005 on the fraction at 1,500 elements (~900 interior elements).
  CHECK(small.interior_solid_fraction == Approx(0.60).margin(0.015));
  CHECK(large.interior_solid_fraction == Approx(0.60).margin(0.008));
  // The seed-to-seed standard deviation is 0.035 at 2,000 elements: 4 of them.
  CHECK(std::abs(small.interior_coordination - large.interior_coordination) < 0.14);

  spec.boundary = PackingBoundary::walls;
  spec.elements = 1500;
  spec.box_side_m = 1.0e-3;
  const SampleFabric walls = sample_fabric(build_sample(spec));
  INFO("with walls: interior solid fraction " << walls.interior_solid_fraction);
  CHECK(walls.interior_solid_fraction > 0.63);
}

TEST_CASE("small sample: bonds sorted and unique with i < j", "[builder]") {
  const SampleGeometry& s = small_sample();
  REQUIRE_FALSE(s.bonds.empty());
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    REQUIRE(s.bonds[k].i < s.bonds[k].j);
    REQUIRE(s.bonds[k].j < s.size());
    if (k > 0) {
      const BondPair& p = s.bonds[k - 1];
      REQUIRE((p.i < s.bonds[k].i || (p.i == s.bonds[k].i && p.j < s.bonds[k].j)));
    }
  }
}

TEST_CASE("small sample: face sets are exactly the elements near each wall", "[builder]") {
  const SampleGeometry& s = small_sample();
  const PackingSpec spec = small_spec();
  const double tol = spec.face_tolerance * builder::nominal_mean_radius(spec);
  for (int f = 0; f < kFaceCount; ++f) {
    INFO("face " << kFaceNames[f]);
    const int a = f / 2;
    const bool plus = f % 2 == 1;
    std::vector<Index> expected;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const bool on = plus ? s.position[k][a] + s.radius[k] >= s.box_max[a] - tol
                           : s.position[k][a] - s.radius[k] <= s.box_min[a] + tol;
      if (on) expected.push_back(static_cast<Index>(k));
    }
    CHECK(s.faces[f] == expected);
    CHECK(s.faces[f].size() > 50);  // a full layer: ~ (side / 2 r_mean)^2 x packing
    CHECK(std::is_sorted(s.faces[f].begin(), s.faces[f].end()));
  }
}

TEST_CASE("small sample: Hilbert order keeps bond ends close in index", "[builder][hilbert]") {
  const SampleGeometry& s = small_sample();
  // The same bonds under a random renumbering of the elements.
  std::vector<Index> perm(s.size());
  for (std::size_t k = 0; k < perm.size(); ++k) perm[k] = static_cast<Index>(k);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
  std::vector<BondPair> shuffled;
  for (const BondPair& b : s.bonds)
    shuffled.push_back({std::min(perm[b.i], perm[b.j]), std::max(perm[b.i], perm[b.j])});
  const double ordered = median_index_span(s.bonds);
  const double random = median_index_span(shuffled);
  INFO("median |i - j|: Hilbert " << ordered << ", random " << random);
  CHECK(ordered < 0.1 * random);
}

TEST_CASE("build is deterministic for a seed and any thread count", "[builder]") {
  PackingSpec spec = small_spec(21);
  spec.elements = 800;
  spec.box_side_m = 0.8e-3;
  spec.solid_fraction = 0.55;
  const SampleGeometry a = build_sample(spec);
  const SampleGeometry b = with_other_thread_count([&] { return build_sample(spec); });
  CHECK(same_sample(a, b));
  spec.seed = 22;
  CHECK_FALSE(same_sample(a, build_sample(spec)));
}

TEST_CASE("FIRE relaxation: overlaps shrink and the result is independent of threads", "[builder]") {
  // 3,000 random (overlapping) spheres of mean radius 1 at phi ~ 0.45, normalised units.
  const std::size_t n = 3000;
  const double side = std::cbrt(n * 4.0 / 3.0 * dem::kPi / 0.45);
  std::mt19937_64 rng(5);
  std::vector<Vec3> start(n);
  std::vector<double> rad(n);
  for (std::size_t k = 0; k < n; ++k) {
    rad[k] = 0.875 + 0.25 * builder::uniform01(rng);
    for (int a = 0; a < 3; ++a)
      start[k][a] = rad[k] + (side - 2 * rad[k]) * builder::uniform01(rng);
  }
  builder::RelaxParams params;
  params.max_iterations = 400;
  params.parallel_min_elements = 0;  // exercise the OpenMP path even for this small system
  const double before = builder::max_overlap(start, rad, n, side);
  std::vector<Vec3> a = start, b = start;
  const builder::RelaxResult ra = builder::relax_overlaps(a, rad, n, side, params);
  const builder::RelaxResult rb =
      with_other_thread_count([&] { return builder::relax_overlaps(b, rad, n, side, params); });
  CHECK(before > 1.0);
  CHECK(ra.max_overlap < 0.1 * before);
  CHECK(ra.max_overlap == builder::max_overlap(a, rad, n, side));
  CHECK(ra.iterations == rb.iterations);
  CHECK(a == b);
  params.threads = 3;  // an explicit team size, as `--threads` gives the packing
  std::vector<Vec3> c = start;
  CHECK(builder::relax_overlaps(c, rad, n, side, params).iterations == ra.iterations);
  CHECK(a == c);
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      REQUIRE(a[k][d] >= rad[k]);
      REQUIRE(a[k][d] <= side - rad[k]);
    }
}

TEST_CASE("FIRE relaxation in a periodic cube: pairs through the faces, centres wrapped, any thread count", "[builder]") {
  const std::size_t n = 2000;
  const double side = std::cbrt(n * 4.0 / 3.0 * dem::kPi / 0.50);
  std::mt19937_64 rng(9);
  std::vector<Vec3> pos(n);
  std::vector<double> rad(n);
  for (std::size_t k = 0; k < n; ++k) {
    rad[k] = 0.875 + 0.25 * builder::uniform01(rng);
    for (int a = 0; a < 3; ++a) pos[k][a] = side * builder::uniform01(rng);
  }
  // Two spheres overlapping only through the x faces.
  pos[0] = Vec3(0.1, 0.5 * side, 0.5 * side);
  pos[1] = Vec3(side - 0.2, 0.5 * side, 0.5 * side);
  CHECK(builder::max_overlap(pos, rad, n, side, true) >= rad[0] + rad[1] - 0.3 - 1e-12);
  builder::RelaxParams params;
  params.periodic = true;
  params.max_iterations = 20000;
  params.parallel_min_elements = 0;  // the OpenMP path, compared with another thread count below
  std::vector<Vec3> other = pos;
  const builder::RelaxResult r = builder::relax_overlaps(pos, rad, n, side, params);
  const builder::RelaxResult r_other =
      with_other_thread_count([&] { return builder::relax_overlaps(other, rad, n, side, params); });
  CHECK(r.iterations == r_other.iterations);
  CHECK(pos == other);
  CHECK(r.converged);
  CHECK(r.max_overlap == builder::max_overlap(pos, rad, n, side, true));
  const builder::PackBox box{side, true};
  CHECK(box.separation(pos[0], pos[1]).norm() >= rad[0] + rad[1] - params.tolerance);
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      REQUIRE(pos[k][d] >= 0);
      REQUIRE(pos[k][d] < side);
    }
}

TEST_CASE("periodic cell grid: the neighbour cells wrap, each visited once", "[builder]") {
  for (const double side : {10.0, 2.5, 1.2}) {  // 10, 2 and 1 cells per axis
    const builder::CellGrid g = builder::CellGrid::make_periodic(side, 1.0);
    INFO("side " << side << ", " << g.n[0] << " cells per axis");
    CHECK(g.cell * g.n[0] == Approx(side).epsilon(1e-15));
    std::vector<std::size_t> cells;
    g.for_each_neighbour_cell(Vec3(0.01, 0.5 * side, side - 0.01), [&](std::size_t c) { cells.push_back(c); });
    const std::size_t per_axis = std::min(g.n[0], 3);
    CHECK(cells.size() == per_axis * per_axis * per_axis);
    CHECK(std::set<std::size_t>(cells.begin(), cells.end()).size() == cells.size());
    if (g.n[0] >= 3) {  // the corner cell across all three faces is among them
      const std::size_t across = g.index(g.n[0] - 1, g.n[1] / 2 - 1, 0);
      CHECK(std::count(cells.begin(), cells.end(), across) == 1);
    }
  }
}

TEST_CASE("build_sample reports progress and stats", "[builder]") {
  PackingSpec spec = small_spec(5);
  spec.elements = 400;
  spec.box_side_m = 0.7e-3;
  spec.solid_fraction = 0.55;
  std::set<std::string> phases;
  SampleStats st;
  const SampleGeometry s =
      build_sample(spec, &st, [&](const std::string& phase, double f) {
        CHECK(f >= 0.0);
        CHECK(f <= 1.0);
        phases.insert(phase);
      });
  for (const char* p : {"fill", "insert", "relax", "delaunay", "reorder"}) CHECK(phases.count(p));
  CHECK(st.elements == s.size());
  CHECK(st.bonds == s.bonds.size());
  CHECK(st.delaunay_edges == st.bonds + st.dropped_edges);
  CHECK(st.packing_seconds > 0);
}

TEST_CASE("build_sample rejects bad specs", "[builder]") {
  PackingSpec spec;
  spec.elements = 3;
  CHECK_THROWS_AS(build_sample(spec), std::invalid_argument);
  spec = PackingSpec{};
  spec.solid_fraction = 0.8;
  CHECK_THROWS_AS(build_sample(spec), std::invalid_argument);
  spec = PackingSpec{};
  spec.box_side_m = -1;
  CHECK_THROWS_AS(build_sample(spec), std::invalid_argument);
}

TEST_CASE("10000 elements: coordination and isotropy as in the paper", "[builder][.slow]") {
  PackingSpec spec;  // defaults: 10,000 elements in a 2.2 mm cube, phi = 0.60
  SampleStats st;
  const SampleGeometry s = build_sample(spec, &st);
  REQUIRE(s.size() == 10000);
  CHECK(st.coordination > 13.0);
  CHECK(st.coordination < 14.5);
  CHECK(st.max_overlap_ratio < 0.011);
  CHECK(st.min_element_bonds >= 4);
  for (const double e : st.fabric_eigenvalues) CHECK(e == Approx(1.0 / 3.0).margin(0.005));
}
