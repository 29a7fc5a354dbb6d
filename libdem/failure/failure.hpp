// Brittle failure (paper section 4.5): each element's equivalent Cauchy stress (eq. 13), the
// tensile hydrostatic criterion (eq. 14) and the breaking of the half of its bonds on the
// tensile side of the crack plane (eq. 15). Broken bonds stay broken (no contact, no closure).
//
// Element volume Omega_i: the sphere volume divided by the sample's solid fraction, so that
// the volumes tile the sample and the mean of sigma_i over the elements is the macroscopic
// stress. This choice sets sigma_mu_f: with the bare sphere volume the same criterion would
// trigger at a macroscopic stress lower by the solid fraction (about 0.6).
//
// d_i is the eigenvector of the largest principal stress; an eigenvector's sign is arbitrary,
// and it decides which half of the bonds breaks, so it is fixed deterministically: the
// component of largest magnitude is made positive (the first such component on a tie).
#pragma once

#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"

#include <cstdint>
#include <vector>

namespace dem {

struct BreakEvent {
  std::uint64_t iteration = 0;
  double temperature_K = 0;
  Index element = 0;   // the element whose criterion triggered
  Index bond = 0;      // the bond broken
  Vec3 position;       // the element's centre [m]
  double hydrostatic_Pa = 0;  // (1/3) trace sigma_i when it broke
};

// Equivalent Cauchy stress tensor of element e, eq. (13), at the current positions and the
// temperature offset dT = T - T0, over its intact bonds:
// sigma = 1/(2 Omega) sum_j 1/2 (r_ij (x) f_ij + f_ij (x) r_ij), tension positive [Pa]. The bond
// forces are evaluated again (bond_result()), with the bits of the bond pass.
Mat3 equivalent_stress(const ElementStore& el, const BondStore& bonds, const Adjacency& adj,
                       Index e, double volume, double dT);

// Direction of the largest principal stress with the sign rule above.
Vec3 principal_direction(const Mat3& sigma);

// Calls f(bond) for each intact bond of element e with r_ij . d > 0 (eq. 15), in CSR order.
template <class F>
void for_each_tensile_bond(const ElementStore& el, const BondStore& bonds, const Adjacency& adj, Index e,
                           const Vec3& d, F&& f) {
  const Vec3 xe = el.position.get(e);
  for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
    const std::uint32_t b = adj.entry[k] >> 1;
    if (bonds.broken[b]) continue;
    const Index other = (adj.entry[k] & 1u) ? bonds.i[b] : bonds.j[b];
    if ((el.position.get(other) - xe).dot(d) > 0) f(b);
  }
}

// Breaks, for one triggered element, its intact bonds with r_ij . d > 0 (eq. 15); appends
// one event per broken bond. Returns the number broken.
std::size_t break_tensile_half(const ElementStore& el, BondStore& bonds, const Adjacency& adj,
                               Index e, const Vec3& d, BreakEvent event,
                               std::vector<BreakEvent>& log);

}  // namespace dem
