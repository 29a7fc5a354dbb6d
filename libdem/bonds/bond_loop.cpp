#include "bonds/bond_loop.hpp"

#include "bonds/cohesive_beam.hpp"

namespace dem {
namespace {

__attribute__((always_inline)) inline BeamKinematics kinematics(const ElementStore& el, const BondStore& bonds,
                                                              std::size_t b) {
  const Index i = bonds.i[b], j = bonds.j[b];
  return {el.position.get(i), el.position.get(j), el.orientation.get(i), el.orientation.get(j),
          bonds.frame0.get(b)};
}

BeamStiffness stiffness(const BondStore& bonds, std::size_t b, double dT) {
  return {bonds.l0[b] * (1.0 + bonds.alpha[b] * dT), bonds.k_axial[b], bonds.k_bend[b],
          bonds.k_twist[b]};
}

}  // namespace

void evaluate_bonds(const ElementStore& el, BondStore& bonds, double dT, int threads) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bonds.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n >= kParallelMinimum)
  for (std::ptrdiff_t b = 0; b < n; ++b) {
    BeamResult r = cohesive_beam(kinematics(el, bonds, b), stiffness(bonds, b, dT));
    const double intact = bonds.broken[b] ? 0.0 : 1.0;
    bonds.force_j.set(b, intact * r.force_j);
    bonds.torque_i.set(b, intact * r.torque_i);
    bonds.torque_j.set(b, intact * r.torque_j);
    bonds.virial[b] = intact * r.virial;
  }
}

void gather_bond_forces(ElementStore& el, const BondStore& bonds, const Adjacency& adj,
                        double* virial_sum, int threads) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n >= kParallelMinimum)
  for (std::ptrdiff_t e = 0; e < n; ++e) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, w = 0;
    for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
      const std::uint32_t b = adj.entry[k] >> 1;
      const bool j_end = adj.entry[k] & 1u;
      const double sign = j_end ? 1.0 : -1.0;
      fx += sign * bonds.force_j.x[b];
      fy += sign * bonds.force_j.y[b];
      fz += sign * bonds.force_j.z[b];
      const Vec3Array& t = j_end ? bonds.torque_j : bonds.torque_i;
      tx += t.x[b];
      ty += t.y[b];
      tz += t.z[b];
      w += bonds.virial[b];
    }
    virial_sum[e] = w;
    el.force.x[e] = fx;
    el.force.y[e] = fy;
    el.force.z[e] = fz;
    el.torque.x[e] = tx;
    el.torque.y[e] = ty;
    el.torque.z[e] = tz;
  }
}

double bond_energy(const ElementStore& el, const BondStore& bonds, double dT) {
  double u = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (!bonds.broken[b]) u += cohesive_beam(kinematics(el, bonds, b), stiffness(bonds, b, dT)).energy;
  return u;
}

}  // namespace dem
