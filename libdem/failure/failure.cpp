#include "thermodem/failure/failure.hpp"

#include "thermodem/bonds/bond_loop.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace dem {

Mat3 equivalent_stress(const ElementStore& el, const BondStore& bonds, const Adjacency& adj,
                       Index e, double volume, double dT) {
  Mat3 s = Mat3::Zero();
  for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
    const std::uint32_t b = adj.entry[k] >> 1;
    if (bonds.broken[b]) continue;  // it carries nothing (adding its zeros changes no bit)
    // For either end, r_ij (x) f_ij = -(x_j - x_i) (x) F_j of the bond (both signs flip).
    const Vec3 d = el.position.get(bonds.j[b]) - el.position.get(bonds.i[b]);
    const Vec3 F = bond_result(el, bonds, b, dT).force_j;
    const Mat3 rf = -d * F.transpose();
    s += 0.5 * (rf + rf.transpose());
  }
  return s / (2.0 * volume);
}

Vec3 principal_direction(const Mat3& sigma) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(sigma);  // eigenvalues ascending
  Vec3 d = eig.eigenvectors().col(2);
  int big = 0;
  for (int c = 1; c < 3; ++c)
    if (std::fabs(d[c]) > std::fabs(d[big])) big = c;
  return d[big] < 0 ? Vec3(-d) : d;
}

std::size_t break_tensile_half(const ElementStore& el, BondStore& bonds, const Adjacency& adj,
                               Index e, const Vec3& d, BreakEvent event,
                               std::vector<BreakEvent>& log) {
  std::size_t n = 0;
  for_each_tensile_bond(el, bonds, adj, e, d, [&](std::uint32_t b) {
    bonds.broken[b] = 1;
    event.bond = b;
    log.push_back(event);
    ++n;
  });
  return n;
}

}  // namespace dem
