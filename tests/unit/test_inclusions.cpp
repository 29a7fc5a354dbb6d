// Random spherical inclusions (paper section 6): fractions, non-overlap, radii, determinism,
// the clipped-sphere volume against closed forms, phases from element centres.
#include <catch2/catch.hpp>

#include "support/lattice.hpp"
#include "support/small_sample.hpp"
#include "thermodem/builder/inclusions.hpp"
#include "thermodem/builder/sample_builder.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace dem;

namespace {

using dem::kPi;

using dem::sphere_volume;

// An empty sample (no elements) with the paper's 2.2 mm cubic box.
SampleGeometry paper_box() {
  SampleGeometry g;
  g.box_min = Vec3::Zero();
  g.box_max = Vec3::Constant(2.2e-3);
  return g;
}

// The small built sample (~1,500 elements), shared.
const SampleGeometry& small_sample() { return dem::testing::small_packed_sample(); }

// Brute-force Monte Carlo-free reference: the clipped volume on a fine 3-D midpoint grid.
double grid_volume(const Vec3& c, double r, const Vec3& lo, const Vec3& hi, int n) {
  const Vec3 a = lo.cwiseMax(c - Vec3::Constant(r));
  const Vec3 b = hi.cwiseMin(c + Vec3::Constant(r));
  if ((b - a).minCoeff() <= 0) return 0;
  const Vec3 h = (b - a) / n;
  double count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 p = a + Vec3((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        count += (p - c).squaredNorm() < r * r;
      }
  return count * h.prod();
}

}  // namespace

TEST_CASE("inclusions: clipped sphere volume matches the closed forms", "[inclusions]") {
  const Vec3 lo = Vec3::Zero(), hi = Vec3::Constant(1.0);
  const double r = 0.3;
  const double full = sphere_volume(r);
  const double tol = 1e-12;
  CHECK(clipped_sphere_volume(Vec3(0.5, 0.5, 0.5), r, lo, hi) == Approx(full).epsilon(tol));
  // Centred on a face: half; on an edge: a quarter; on a corner: an eighth (every face,
  // edge and corner of the box, in every orientation).
  for (int a = 0; a < 3; ++a)
    for (double side : {0.0, 1.0}) {
      Vec3 c = Vec3::Constant(0.5);
      c[a] = side;
      CHECK(clipped_sphere_volume(c, r, lo, hi) == Approx(full / 2).epsilon(tol));
    }
  for (int a = 0; a < 3; ++a)
    for (double s1 : {0.0, 1.0})
      for (double s2 : {0.0, 1.0}) {
        Vec3 c = Vec3::Constant(0.5);
        c[a] = s1;
        c[(a + 1) % 3] = s2;
        CHECK(clipped_sphere_volume(c, r, lo, hi) == Approx(full / 4).epsilon(tol));
      }
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0})
        CHECK(clipped_sphere_volume(Vec3(x, y, z), r, lo, hi) == Approx(full / 8).epsilon(tol));
  // One plane at distance d: the sphere minus a cap of height r - d.
  const double d = 0.1, hcap = r - d;
  CHECK(clipped_sphere_volume(Vec3(0.5, d, 0.5), r, lo, hi) ==
        Approx(full - kPi * hcap * hcap * (3 * r - hcap) / 3).epsilon(tol));
  // Outside, and a box inside the sphere.
  CHECK(clipped_sphere_volume(Vec3(-0.5, 0.5, 0.5), r, lo, hi) == 0);
  CHECK(clipped_sphere_volume(Vec3(0.5, 0.5, 0.5), 2.0, lo, hi) == Approx(1.0).epsilon(tol));
}

TEST_CASE("inclusions: clipped sphere volume of generic cuts agrees with refinement", "[inclusions]") {
  // Near a corner (three cut planes), near an edge, and a thin box that cuts a sphere on
  // both sides of two axes. A fine midpoint grid gives a reference to ~1e-4; the quadrature
  // must also agree with its own value on a box shifted by a tiny amount (continuity).
  const Vec3 lo = Vec3::Zero(), hi = Vec3(1.0, 0.5, 0.8);
  const std::vector<std::pair<Vec3, double>> cases = {
      {Vec3(0.1, 0.13, 0.07), 0.25}, {Vec3(0.95, 0.2, 0.04), 0.2}, {Vec3(0.5, 0.25, 0.7), 0.3},
      {Vec3(0.02, 0.48, 0.79), 0.3}, {Vec3(0.5, 0.25, 0.4), 0.45}, {Vec3(0.3, 0.1, 0.1), 0.6}};
  for (const auto& [c, r] : cases) {
    const double v = clipped_sphere_volume(c, r, lo, hi);
    CHECK(v == Approx(grid_volume(c, r, lo, hi, 200)).epsilon(2e-3));
    CHECK(v <= sphere_volume(r));
    const Vec3 eps = Vec3::Constant(1e-12);
    CHECK(clipped_sphere_volume(c + eps, r, lo, hi) == Approx(v).epsilon(1e-9));
  }
  // Monotone in the radius and exact at the ends.
  double prev = 0;
  for (int k = 1; k <= 40; ++k) {
    const double v = clipped_sphere_volume(Vec3(0.1, 0.13, 0.07), 0.02 * k, lo, hi);
    CHECK(v >= prev);
    prev = v;
  }
  CHECK(clipped_sphere_volume(Vec3(0.1, 0.13, 0.07), 2.0, lo, hi) == Approx(0.4).epsilon(1e-12));
}

TEST_CASE("inclusions: the target fraction is reached for 5 to 45 percent", "[inclusions]") {
  for (double target : {0.05, 0.15, 0.30, 0.45}) {
    SampleGeometry g = paper_box();
    InclusionSpec spec;
    spec.volume_fraction = target;
    spec.seed = 3;
    const auto t0 = std::chrono::steady_clock::now();
    const InclusionReport rep = add_inclusions(g, spec);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO("target " << target << ": " << rep.inclusions.size() << " inclusions, fraction "
                   << rep.geometric_fraction << " in " << seconds << " s");
    // With a radius spread the last radius (or a common narrowing of the radii) lands
    // the fraction on the target: stated tolerance 1e-9 absolute.
    CHECK(std::abs(rep.geometric_fraction - target) < 1e-9);
    CHECK(rep.target_fraction == target);
    CHECK(seconds < 1.0);
    // Geometric fraction recomputed from the list.
    double v = 0;
    for (const Inclusion& inc : rep.inclusions)
      v += clipped_sphere_volume(inc.centre, inc.radius, g.box_min, g.box_max);
    CHECK(v / (2.2e-3 * 2.2e-3 * 2.2e-3) == Approx(rep.geometric_fraction).epsilon(1e-12));
    // Non-overlapping, radii within the spread, centres in the box.
    for (std::size_t i = 0; i < rep.inclusions.size(); ++i) {
      const Inclusion& a = rep.inclusions[i];
      CHECK(a.radius >= 250e-6 * 0.9 * (1 - 1e-12));
      CHECK(a.radius <= 250e-6 * 1.1 * (1 + 1e-12));
      CHECK((a.centre.array() >= 0).all());
      CHECK((a.centre.array() <= 2.2e-3).all());
      for (std::size_t j = i + 1; j < rep.inclusions.size(); ++j) {
        const Inclusion& b = rep.inclusions[j];
        CHECK((a.centre - b.centre).norm() >= (a.radius + b.radius) * (1 - 1e-12));
      }
    }
  }
}

TEST_CASE("inclusions: without a radius spread the fraction is close to the target", "[inclusions]") {
  for (double target : {0.05, 0.30, 0.45}) {
    SampleGeometry g = paper_box();
    InclusionSpec spec;
    spec.volume_fraction = target;
    spec.radius_spread = 0;
    const InclusionReport rep = add_inclusions(g, spec);
    // Stated tolerance: a fifth of one inclusion's volume (1.2e-3 of the box).
    INFO("target " << target << ": fraction " << rep.geometric_fraction);
    CHECK(std::abs(rep.geometric_fraction - target) < 0.2 * sphere_volume(250e-6) / std::pow(2.2e-3, 3));
    for (const Inclusion& inc : rep.inclusions) CHECK(inc.radius == 250e-6);
  }
}

TEST_CASE("inclusions: some spheres are cut by the faces", "[inclusions]") {
  SampleGeometry g = paper_box();
  InclusionSpec spec;
  spec.volume_fraction = 0.30;
  const InclusionReport rep = add_inclusions(g, spec);
  std::size_t cut = 0;
  for (const Inclusion& inc : rep.inclusions)
    cut += clipped_sphere_volume(inc.centre, inc.radius, g.box_min, g.box_max) <
           sphere_volume(inc.radius) * (1 - 1e-9);
  CHECK(cut > 0);
  CHECK(cut < rep.inclusions.size());
}

TEST_CASE("inclusions: a seed gives the same inclusions and another seed different ones", "[inclusions]") {
  InclusionSpec spec;
  spec.volume_fraction = 0.40;
  spec.seed = 5;
  SampleGeometry g1 = paper_box(), g2 = paper_box(), g3 = paper_box();
  const InclusionReport a = add_inclusions(g1, spec);
  const InclusionReport b = add_inclusions(g2, spec);
  REQUIRE(a.inclusions.size() == b.inclusions.size());
  for (std::size_t i = 0; i < a.inclusions.size(); ++i) {
    CHECK(a.inclusions[i].centre == b.inclusions[i].centre);
    CHECK(a.inclusions[i].radius == b.inclusions[i].radius);
  }
  CHECK(a.geometric_fraction == b.geometric_fraction);
  spec.seed = 6;
  const InclusionReport c = add_inclusions(g3, spec);
  CHECK(c.inclusions.front().centre != a.inclusions.front().centre);
}

TEST_CASE("inclusions: phases are exactly the elements whose centres are inside", "[inclusions]") {
  SampleGeometry g = small_sample();
  InclusionSpec spec;
  spec.volume_fraction = 0.30;
  spec.mean_radius_m = 150e-6;
  spec.seed = 2;
  const InclusionReport rep = add_inclusions(g, spec);
  REQUIRE(g.phase.size() == g.size());
  std::size_t inside = 0;
  std::vector<std::size_t> per(rep.inclusions.size(), 0);
  double v_all = 0, v_inc = 0;
  for (std::size_t e = 0; e < g.size(); ++e) {
    int holder = -1;
    for (std::size_t k = 0; k < rep.inclusions.size(); ++k)
      if ((g.position[e] - rep.inclusions[k].centre).norm() < rep.inclusions[k].radius) {
        CHECK(holder == -1);
        holder = static_cast<int>(k);
      }
    const Phase expected = holder >= 0 ? Phase::inclusion : Phase::matrix;
    CHECK(g.phase[e] == expected);
    v_all += sphere_volume(g.radius[e]);
    if (holder >= 0) {
      ++inside;
      ++per[holder];
      v_inc += sphere_volume(g.radius[e]);
    }
  }
  CHECK(rep.inclusion_elements == inside);
  std::size_t holding = 0;
  for (std::size_t k = 0; k < per.size(); ++k) {
    CHECK(rep.inclusions[k].elements == per[k]);
    holding += per[k] > 0;
  }
  REQUIRE(holding > 0);
  CHECK(rep.elements_per_inclusion == Approx(static_cast<double>(inside) / holding));
  CHECK(rep.element_fraction == Approx(v_inc / v_all));
  // The element fraction follows the geometric one (loosely: ~500 inclusion elements).
  CHECK(rep.element_fraction == Approx(rep.geometric_fraction).margin(0.06));

  // Previous phases are overwritten: a zero fraction makes every element matrix.
  spec.volume_fraction = 0;
  const InclusionReport none = add_inclusions(g, spec);
  CHECK(none.inclusions.empty());
  CHECK(none.inclusion_elements == 0);
  CHECK(none.geometric_fraction == 0);
  for (Phase p : g.phase) CHECK(p == Phase::matrix);
}

TEST_CASE("inclusions: centred single inclusion sits at the box centre", "[inclusions]") {
  SampleGeometry g = testing::cubic_lattice(10, 1e-4);  // 1 mm box, spacing 0.1 mm
  InclusionSpec spec;
  spec.centred_single = true;
  spec.mean_radius_m = 0.25e-3;
  spec.volume_fraction = 0.5;  // ignored
  const InclusionReport rep = add_inclusions(g, spec);
  REQUIRE(rep.inclusions.size() == 1);
  CHECK(rep.inclusions[0].centre.isApprox(Vec3::Constant(0.5e-3)));
  CHECK(rep.inclusions[0].radius == 0.25e-3);
  CHECK(rep.geometric_fraction == Approx(sphere_volume(0.25e-3) / 1e-9).epsilon(1e-12));
  CHECK(rep.target_fraction == rep.geometric_fraction);
  // Lattice points within 0.25 mm of the centre (0.5 mm): offsets (k + 0.5) 0.1 mm with
  // sum of squares of (k + 0.5) < 6.25, k in -3..2.
  std::size_t expected = 0;
  for (int i = -5; i < 5; ++i)
    for (int j = -5; j < 5; ++j)
      for (int k = -5; k < 5; ++k)
        expected += (i + 0.5) * (i + 0.5) + (j + 0.5) * (j + 0.5) + (k + 0.5) * (k + 0.5) < 6.25;
  CHECK(rep.inclusion_elements == expected);
  CHECK(rep.inclusions[0].elements == expected);
  CHECK(rep.elements_per_inclusion == Approx(static_cast<double>(expected)));
}

TEST_CASE("inclusions: impossible specs are rejected", "[inclusions]") {
  SampleGeometry g = paper_box();
  InclusionSpec spec;
  spec.volume_fraction = 0.7;
  CHECK_THROWS_AS(add_inclusions(g, spec), std::invalid_argument);
  spec.volume_fraction = -0.1;
  CHECK_THROWS_AS(add_inclusions(g, spec), std::invalid_argument);
  spec.volume_fraction = 0.3;
  spec.mean_radius_m = 0;
  CHECK_THROWS_AS(add_inclusions(g, spec), std::invalid_argument);
  spec.mean_radius_m = 250e-6;
  spec.radius_spread = 1.0;
  CHECK_THROWS_AS(add_inclusions(g, spec), std::invalid_argument);
  spec.radius_spread = 0.1;
  spec.mean_radius_m = 1e-7;  // billions of inclusions
  CHECK_THROWS_WITH(add_inclusions(g, spec), Catch::Matchers::Contains("inclusions"));
  spec.mean_radius_m = 2e-3;  // one inclusion fills the whole box
  CHECK_THROWS_WITH(add_inclusions(g, spec), Catch::Matchers::Contains("too large"));
  spec.mean_radius_m = 250e-6;
  spec.volume_fraction = 0.6;  // beyond what random placement reaches for these sizes
  SampleGeometry small = paper_box();
  small.box_max = Vec3::Constant(1.2e-3);
  CHECK_THROWS_WITH(add_inclusions(small, spec), Catch::Matchers::Contains("could not reach"));
  SampleGeometry empty;
  spec.mean_radius_m = 250e-6;
  CHECK_THROWS_WITH(add_inclusions(empty, spec), Catch::Matchers::Contains("box"));
}
