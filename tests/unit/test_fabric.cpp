// Fabric tensor of a bond network (analysis/fabric.hpp): closed forms and a packed sample.
#include <catch2/catch.hpp>

#include "thermodem/analysis/fabric.hpp"
#include "thermodem/builder/sample_builder.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace dem;

namespace {

const double kThird = 1.0 / 3.0;

// Element 0 at `centre`, one element per direction at centre + length * direction, each
// bonded to element 0.
struct Star {
  std::vector<Vec3> position;
  std::vector<BondPair> bonds;
};
Star star(const std::vector<Vec3>& directions, double length = 1.0, Vec3 centre = Vec3(0.3, -0.2, 0.1)) {
  Star s;
  s.position.push_back(centre);
  for (const Vec3& d : directions) {
    s.bonds.push_back({0, static_cast<Index>(s.position.size())});
    s.position.push_back(centre + length * d);
  }
  return s;
}

}  // namespace

TEST_CASE("fabric: bonds along the three axes in equal numbers are isotropic", "[fabric]") {
  // Two bonds per axis, of different lengths and both senses: n (x) n of an axis-aligned
  // chord is exact, each diagonal sum is 2 and 2/6 is the double nearest 1/3.
  std::vector<Vec3> pos = {{0, 0, 0}, {2.5, 0, 0}, {0, 0.5, 0}, {0, 0, -3}, {-1, 0, 0}, {0, -7, 0}, {0, 0, 0.25}};
  std::vector<BondPair> bonds = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}, {0, 6}};
  const Fabric f = bond_fabric(pos, bonds);
  CHECK(f.bonds == 6);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) CHECK(f.tensor(a, b) == (a == b ? kThird : 0.0));
  for (const double e : f.eigenvalues) CHECK(e == Approx(kThird).margin(1e-15));
  CHECK(f.eigenvalue_spread == Approx(0.0).margin(1e-15));
  CHECK(f.deviatoric_norm == Approx(0.0).margin(1e-15));
}

TEST_CASE("fabric: bonds all along x give (0, 0, 1)", "[fabric]") {
  const Star s = star({{1, 0, 0}, {-1, 0, 0}, {1, 0, 0}}, 0.7);
  const Fabric f = bond_fabric(s.position, s.bonds);
  CHECK(f.bonds == 3);
  CHECK(f.tensor(0, 0) == 1.0);
  CHECK(f.tensor.norm() == Approx(1.0).margin(1e-15));
  CHECK(f.eigenvalues[0] == Approx(0.0).margin(1e-15));
  CHECK(f.eigenvalues[1] == Approx(0.0).margin(1e-15));
  CHECK(f.eigenvalues[2] == Approx(1.0).margin(1e-15));
  CHECK(f.eigenvalue_spread == Approx(1.0).margin(1e-15));
  // F - I/3 = diag(2/3, -1/3, -1/3): norm sqrt(6)/3.
  CHECK(f.deviatoric_norm == Approx(std::sqrt(6.0) / 3.0).epsilon(1e-14));
}

TEST_CASE("fabric: bonds along x and y equally give (0, 1/2, 1/2)", "[fabric]") {
  const Star s = star({{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {-1, 0, 0}});
  const Fabric f = bond_fabric(s.position, s.bonds);
  CHECK(f.eigenvalues[0] == Approx(0.0).margin(1e-15));
  CHECK(f.eigenvalues[1] == Approx(0.5).epsilon(1e-14));
  CHECK(f.eigenvalues[2] == Approx(0.5).epsilon(1e-14));
  CHECK(f.eigenvalue_spread == Approx(0.5).epsilon(1e-14));
  // F - I/3 = diag(1/6, 1/6, -1/3): norm 1/sqrt(6).
  CHECK(f.deviatoric_norm == Approx(1.0 / std::sqrt(6.0)).epsilon(1e-14));
}

TEST_CASE("fabric: isotropic direction sets in any orientation", "[fabric]") {
  // A rotated orthonormal triad: sum e_k (x) e_k = I in any frame.
  const Mat3 R = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Vec3::UnitX()))
                     .toRotationMatrix();
  const Star t = star({R.col(0), R.col(1), R.col(2)}, 0.5);
  const Fabric triad = bond_fabric(t.position, t.bonds);
  for (const double e : triad.eigenvalues) CHECK(e == Approx(kThird).margin(1e-14));
  CHECK(triad.deviatoric_norm == Approx(0.0).margin(1e-14));
  // The six axes of an icosahedron, vertices (0, +-1, +-g), (+-1, +-g, 0), (+-g, 0, +-1),
  // g the golden ratio: each diagonal sum is 4 (1 + g^2) over the 12 vertices, the off-diagonal
  // ones cancel, so F = I/3 (the icosahedron is isotropic to fourth order, not only second).
  const double g = (1 + std::sqrt(5.0)) / 2;
  const Star ico = star({{0, 1, g}, {0, 1, -g}, {1, g, 0}, {1, -g, 0}, {g, 0, 1}, {-g, 0, 1}}, 2.0);
  const Fabric f = bond_fabric(ico.position, ico.bonds);
  CHECK(f.bonds == 6);
  for (const double e : f.eigenvalues) CHECK(e == Approx(kThird).margin(1e-14));
  CHECK(f.eigenvalue_spread == Approx(0.0).margin(1e-14));
  CHECK(f.deviatoric_norm == Approx(0.0).margin(1e-14));
}

TEST_CASE("fabric: interior bonds exclude those with an end near a face", "[fabric]") {
  SampleGeometry s;
  s.box_min = Vec3::Zero();
  s.box_max = Vec3::Constant(10.0);
  s.radius = {1.0, 1.0, 1.0, 1.0};  // margin 2 mean radii = 2
  s.position = {{1.5, 5, 5}, {5, 5, 5}, {7, 5, 5}, {5, 7, 5}};  // element 0 is 1.5 from S_x-
  s.bonds = {{0, 1}, {1, 2}, {1, 3}};
  const SampleFabric f = sample_fabric(s);
  CHECK(f.margin_m == 2.0);
  CHECK(f.interior_elements == 3);
  CHECK(f.interior_coordination == Approx(5.0 / 3.0));  // bonds of elements 1, 2, 3: 3 + 1 + 1
  CHECK(f.all.bonds == 3);
  CHECK(f.all.tensor(0, 0) == Approx(2.0 / 3.0));
  CHECK(f.all.tensor(1, 1) == Approx(1.0 / 3.0));
  CHECK(f.interior.bonds == 2);  // (0, 1) has an end within the margin
  CHECK(f.interior.eigenvalues[0] == Approx(0.0).margin(1e-15));
  CHECK(f.interior.eigenvalues[1] == Approx(0.5));
  CHECK(f.interior.eigenvalues[2] == Approx(0.5));
  // A margin of 1 mean radius keeps element 0 (1.5 from the face) and its bond.
  CHECK(sample_fabric(s, 1.0).interior.bonds == 3);
}

TEST_CASE("fabric: no bonds, and bad bonds", "[fabric]") {
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  const Fabric none = bond_fabric(pos, {});
  CHECK(none.bonds == 0);
  CHECK(none.tensor == Mat3::Zero());
  CHECK(none.deviatoric_norm == 0.0);
  CHECK_THROWS_AS(bond_fabric(pos, {{0, 3}}), std::invalid_argument);  // end out of range
  CHECK_THROWS_AS(bond_fabric(pos, {{1, 2}}), std::invalid_argument);  // zero-length chord
  CHECK(bond_fabric(pos, {{0, 1}, {1, 2}}, [](const BondPair& b) { return b.i == 0; }).bonds == 1);
}

TEST_CASE("fabric: a packed 2,000-element sample is isotropic within its sampling spread", "[fabric][builder]") {
  // The bench's 2,000-element sample: the 10,000-in-2.2-mm element size, phi = 0.60.
  PackingSpec spec;
  spec.elements = 2000;
  spec.box_side_m = 2.2e-3 * std::cbrt(2000.0 / 10000.0);
  spec.seed = 1;
  SampleStats st;
  const SampleGeometry s = build_sample(spec, &st);
  const SampleFabric f = sample_fabric(s);
  INFO("all: " << f.all.bonds << " bonds, eigenvalues " << f.all.eigenvalues[0] << " " << f.all.eigenvalues[1] << " "
               << f.all.eigenvalues[2] << ", |F - I/3| " << f.all.deviatoric_norm);
  INFO("interior: " << f.interior.bonds << " bonds, eigenvalues " << f.interior.eigenvalues[0] << " "
                    << f.interior.eigenvalues[1] << " " << f.interior.eigenvalues[2] << ", |F - I/3| "
                    << f.interior.deviatoric_norm);
  // compute_stats reports the same eigenvalues, bit for bit (it calls bond_fabric).
  CHECK(st.fabric_eigenvalues == f.all.eigenvalues);
  CHECK(f.all.bonds == s.bonds.size());
  REQUIRE(f.interior.bonds > s.bonds.size() / 4);
  CHECK(f.interior.bonds < f.all.bonds);
  CHECK(f.all.tensor.trace() == Approx(1.0).epsilon(1e-14));

  // Tolerance from the sampling spread. For Nb independent isotropic unit vectors, each
  // D = n (x) n - I/3 has zero mean and |D|^2 = 1 - 2/3 + 1/3 = 2/3, so the mean of Nb of them
  // has E |F - I/3|^2 = (2/3) / Nb: rms |F - I/3| = sqrt(2 / (3 Nb)). A traceless symmetric
  // 3x3 tensor's eigenvalues are at most sqrt(2/3) of its norm, so the rms deviation of an
  // eigenvalue from 1/3 is at most (2/3) / sqrt(Nb) (0.0058 for the 13,000 bonds here). The
  // bonds of a packing are not independent (an element's ~13 bonds share an end and spread
  // around it), so we allow 3 times the independent figure: |lambda - 1/3| <= 2 / sqrt(Nb)
  // (0.018 for all bonds, ~0.03 for the interior ones) and |F - I/3| <= 3 sqrt(2 / (3 Nb)).
  // The sample is fixed by its seed, so the check does not flicker; a packing that layers
  // along a direction shifts F by far more than this.
  for (const Fabric* x : {&f.all, &f.interior}) {
    const double nb = static_cast<double>(x->bonds);
    for (const double e : x->eigenvalues) CHECK(e == Approx(kThird).margin(2.0 / std::sqrt(nb)));
    CHECK(x->deviatoric_norm <= 3.0 * std::sqrt(2.0 / (3.0 * nb)));
    CHECK(x->eigenvalue_spread <= x->deviatoric_norm * std::sqrt(2.0) * (1 + 1e-12));  // bound for traceless
  }
}
