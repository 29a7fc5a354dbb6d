// Fabric tensor of a bond network (analysis/fabric.hpp).
#include "thermodem/analysis/fabric.hpp"
#include "thermodem/core/types.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dem {

Fabric bond_fabric(const std::vector<Vec3>& position, const std::vector<BondPair>& bonds,
                   const std::function<bool(const BondPair&)>& keep) {
  Fabric f;
  Mat3 sum = Mat3::Zero();
  for (const BondPair& b : bonds) {
    if (keep && !keep(b)) continue;
    if (b.i >= position.size() || b.j >= position.size())
      throw std::invalid_argument("bond_fabric: bond (" + std::to_string(b.i) + ", " + std::to_string(b.j) +
                                  ") has an end out of range (" + std::to_string(position.size()) + " elements)");
    const Vec3 chord = position[b.j] - position[b.i];
    const double length2 = chord.squaredNorm();
    if (!(length2 > 0))
      throw std::invalid_argument("bond_fabric: bond (" + std::to_string(b.i) + ", " + std::to_string(b.j) +
                                  ") has a zero-length chord");
    const Vec3 n = chord.normalized();
    sum += n * n.transpose();
    ++f.bonds;
  }
  if (f.bonds == 0) return f;
  f.tensor = sum / static_cast<double>(f.bonds);
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(f.tensor, Eigen::EigenvaluesOnly);
  for (int k = 0; k < 3; ++k) f.eigenvalues[k] = eig.eigenvalues()[k];  // ascending
  f.eigenvalue_spread = f.eigenvalues[2] - f.eigenvalues[0];
  f.deviatoric_norm = (f.tensor - Mat3::Identity() / 3.0).norm();
  return f;
}

SampleFabric sample_fabric(const SampleGeometry& s, double margin_radii) {
  SampleFabric out;
  out.all = bond_fabric(s.position, s.bonds);
  if (s.size() == 0) return out;
  const double mean_radius = std::accumulate(s.radius.begin(), s.radius.end(), 0.0) / static_cast<double>(s.size());
  out.margin_m = margin_radii * mean_radius;
  std::vector<char> inside(s.size(), 0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3& p = s.position[k];
    bool in = true;
    for (int a = 0; a < 3; ++a)
      in = in && p[a] - s.box_min[a] > out.margin_m && s.box_max[a] - p[a] > out.margin_m;
    inside[k] = in;
    out.interior_elements += in;
  }
  double interior_volume = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (inside[k]) interior_volume += sphere_volume(s.radius[k]);
  double region = 1;
  for (int a = 0; a < 3; ++a) region *= std::max(0.0, s.box_max[a] - s.box_min[a] - 2 * out.margin_m);
  if (region > 0) out.interior_solid_fraction = interior_volume / region;
  std::size_t interior_ends = 0;  // bond ends at interior elements
  for (const BondPair& b : s.bonds) interior_ends += std::size_t(inside[b.i]) + std::size_t(inside[b.j]);
  if (out.interior_elements > 0)
    out.interior_coordination = static_cast<double>(interior_ends) / static_cast<double>(out.interior_elements);
  // (bond_fabric above has checked every end against the element count)
  out.interior = bond_fabric(s.position, s.bonds, [&](const BondPair& b) { return inside[b.i] && inside[b.j]; });
  return out;
}

}  // namespace dem
