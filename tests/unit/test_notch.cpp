// sample.notch (builder/notch.hpp): which bonds the cut removes, against a closed form on a
// cubic lattice and a brute-force search on a packed sample; its facet area; bad boxes.
#include "support/lattice.hpp"
#include "support/small_sample.hpp"
#include "thermodem/builder/notch.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>

using namespace dem;
using Catch::Contains;

namespace {

// Brute force: walks the segment a-b in 4096 steps and reports whether one step passes the
// plane x_normal = position at a point nearer the face than depth. `ambiguous` counts the
// segments whose crossing lies within a step of the depth or whose end lies on the plane.
bool walk_crosses(const Vec3& a, const Vec3& b, const NotchSpec& n, const Vec3& lo, const Vec3& hi,
                  int& ambiguous) {
  constexpr int kSteps = 4096;
  const int f = static_cast<int>(n.face) / 2;
  const bool plus = static_cast<int>(n.face) % 2 == 1;
  const double step_along_face = std::fabs(b[f] - a[f]) / kSteps;
  for (int s = 0; s < kSteps; ++s) {
    const Vec3 p = a + (b - a) * (static_cast<double>(s) / kSteps);
    const Vec3 q = a + (b - a) * (static_cast<double>(s + 1) / kSteps);
    const double dp = p[n.normal_axis] - n.position_m, dq = q[n.normal_axis] - n.position_m;
    if (dp == 0 || dq == 0) ++ambiguous;
    if (!((dp < 0) != (dq < 0))) continue;
    const double depth = plus ? hi[f] - p[f] : p[f] - lo[f];
    if (std::fabs(depth - n.depth_m) <= 2 * step_along_face) ++ambiguous;
    return depth < n.depth_m;
  }
  return false;
}

std::set<std::pair<Index, Index>> pairs(const SampleGeometry& g) {
  std::set<std::pair<Index, Index>> s;
  for (const BondPair& b : g.bonds) s.emplace(b.i, b.j);
  return s;
}

}  // namespace

TEST_CASE("a notch on a cubic lattice cuts the bonds a closed count gives, their facets a^2 each", "[notch]") {
  // 6 x 6 x 6 lattice of spacing a, 6 nearest and 12 face-diagonal neighbours; the plane
  // x = 3a between the layers x = 2.5a and 3.5a, cut from y- to depth 2.25a. Crossing the plane:
  //   x bonds at y = (j + 1/2) a: rows j = 0, 1, times 6 z                              12
  //   xz diagonals at y = (j + 1/2) a: rows j = 0, 1, times 10 (z, z +- 1) pairs         20
  //   xy diagonals cross at y = (j + 1) a (j to j + 1) or j a (j to j - 1): j = 0, 1 and
  //   j = 1, 2, times 6 z                                                               24
  // The Voronoi cells are cubes: an x bond's facet is a^2, a diagonal's is none.
  constexpr double a = 1e-4;
  SampleGeometry g = testing::cubic_lattice(6, a);
  const std::size_t before = g.bonds.size();
  NotchSpec n;
  n.normal_axis = 0;
  n.position_m = 3 * a;
  n.face = Face::y_minus;
  n.depth_m = 2.25 * a;
  const NotchReport r = cut_notch(g, n);
  CHECK(r.cut_bonds == 56);
  CHECK(g.bonds.size() == before - 56);
  CHECK(r.cut_facet_area_m2 == Approx(12 * a * a).epsilon(1e-9));
  CHECK(r.area_density_per_m() == Approx(12 * a * a / std::pow(6 * a, 3)).epsilon(1e-9));
  CHECK(r.nominal_area_m2 == Approx(2.25 * a * 6 * a).epsilon(1e-12));
  SECTION("from the opposite face, the same count by symmetry") {
    SampleGeometry h = testing::cubic_lattice(6, a);
    n.face = Face::y_plus;
    CHECK(cut_notch(h, n).cut_bonds == 56);
  }
}

TEST_CASE("a notch cuts exactly the bonds whose segment crosses the half-plane (brute force)", "[notch]") {
  const SampleGeometry& packed = testing::small_packed_sample();
  struct Case {
    int normal;
    Face face;
    double position, depth;
  };
  const Case cases[] = {{0, Face::y_minus, 0.5e-3, 0.3e-3}, {0, Face::z_plus, 0.37e-3, 0.61e-3},
                        {2, Face::x_minus, 0.52e-3, 0.45e-3}};
  for (const Case& c : cases) {
    NotchSpec n;
    n.normal_axis = c.normal;
    n.face = c.face;
    n.position_m = c.position;
    n.depth_m = c.depth;
    SampleGeometry g = packed;
    const NotchReport r = cut_notch(g, n);
    const auto kept = pairs(g);
    int ambiguous = 0;
    std::size_t expected = 0;
    for (const BondPair& b : packed.bonds) {
      const bool cross = walk_crosses(packed.position[b.i], packed.position[b.j], n, packed.box_min, packed.box_max, ambiguous);
      expected += cross;
      CHECK(kept.count({b.i, b.j}) == (cross ? 0u : 1u));
    }
    CHECK(ambiguous == 0);  // no segment the walk cannot decide
    CHECK(r.cut_bonds == expected);
    CHECK(r.cut_bonds > 20);  // the cut does cross the sample
    CHECK(r.cut_bonds + g.bonds.size() == packed.bonds.size());
    CHECK(std::is_sorted(g.bonds.begin(), g.bonds.end(),
                         [](const BondPair& p, const BondPair& q) { return p.i != q.i ? p.i < q.i : p.j < q.j; }));
    // The facets cut are a depth x width strip of the plane, up to its ragged edges: the cells
    // the plane passes tile it, so their shared faces cover about the strip's area.
    CHECK(r.cut_facet_area_m2 > 0.5 * r.nominal_area_m2);
    CHECK(r.cut_facet_area_m2 < 2.0 * r.nominal_area_m2);
  }
}

TEST_CASE("a notch outside the box or along its own normal is refused, naming the field", "[notch]") {
  SampleGeometry g = testing::cubic_lattice(4, 1e-4);  // box [0, 4e-4]^3
  NotchSpec n;
  n.normal_axis = 0;
  n.position_m = 2e-4;
  n.face = Face::y_minus;
  n.depth_m = 1e-4;
  auto refused = [&](NotchSpec bad, const char* field) {
    SampleGeometry h = g;
    CHECK_THROWS_WITH(cut_notch(h, bad), Contains(field));
    CHECK(h.bonds.size() == g.bonds.size());
  };
  NotchSpec bad = n;
  bad.face = Face::x_plus;
  refused(bad, "face");
  bad = n;
  bad.position_m = 4e-4;
  refused(bad, "position_m");
  bad = n;
  bad.depth_m = 4e-4;
  refused(bad, "depth_m");
  bad = n;
  bad.depth_m = 0;
  refused(bad, "depth_m");
}
