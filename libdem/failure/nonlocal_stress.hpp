// The non-local failure rule (`failure.rule: nonlocal`): eq. (14) and eq. (15) of the paper applied
// to each element's equivalent stress (eq. 13) averaged over its neighbourhood of radius l, the
// non-local integral average of Pijaudier-Cabot & Bazant (J. Eng. Mech. 113, 1987) in the form of
// Bazant & Jirasek (J. Eng. Mech. 128, 2002, "Nonlocal integral formulations of plasticity and
// damage", eqs. 2-4 and the truncated quartic "bell" weight of their eq. 9):
//
//   sigma_bar_i = sum_j a_ij sigma_j,   a_ij = w(r_ij) Omega_j / sum_k w(r_ik) Omega_k,
//   w(r) = (1 - r^2 / l^2)^2 for r < l, 0 beyond,
//
// over the elements j of i's phase (i itself included, w(0) = 1) whose reference centres lie within
// l of i's. Omega_j is eq. (13)'s element volume. The weights of each element are renormalised over
// the elements it has, so near the sample's free faces (and at an interface to the other phase,
// which is averaged apart: an inclusion's stress is not the matrix's) the average is taken over the
// part of the ball inside the material, as Bazant & Jirasek's eq. 4 does at a boundary; a uniform
// field is reproduced everywhere. The lists come from the reference positions (small strains) and
// are built once per engine: derived, not state, so checkpoints hold nothing of this rule but its
// radius. The mean hydrostatic stress triggers (eq. 14 against the element's sigma_f_mu); the
// averaged tensor's largest principal direction picks the tensile half of the element's bonds
// (eq. 15, failure.hpp's principal_direction and break_tensile_half).
//
// An element with no neighbour within l (l below the nearest spacing) is decided exactly as the
// paper's rule decides it (its own virial sum against 6 Omega sigma_f), so with such a radius the
// rule is the paper's, bit for bit.
#pragma once

#include "thermodem/core/element_store.hpp"
#include "thermodem/core/material.hpp"
#include "thermodem/core/thread_team.hpp"
#include "thermodem/core/types.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// The bell weight w = (1 - r^2 / l^2)^2 for r^2 < l^2, else 0.
inline double bell_weight(double r2, double l2) {
  if (!(r2 < l2)) return 0.0;
  const double u = 1.0 - r2 / l2;
  return u * u;
}

// Each element's neighbours within the radius (its own phase, itself first, then ascending) and
// their normalised weights a_ij, in compressed rows: element i owns [offset[i], offset[i + 1]).
struct NonlocalWeights {
  std::vector<std::uint32_t> offset;
  std::vector<Index> neighbour;
  std::vector<double> weight;

  std::size_t size() const { return offset.empty() ? 0 : offset.size() - 1; }
  // Whether element i averages over itself alone.
  bool alone(Index i) const { return offset[i + 1] - offset[i] == 1; }
  // sum_j a_ij f[j], in the list's order (the same bits on any thread count).
  double average(Index i, const double* f) const {
    double s = 0;
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) s += weight[k] * f[neighbour[k]];
    return s;
  }
};

// The lists for elements at `reference` of the given phases and volumes, within `radius` [m] > 0
// (a cell grid of cells at least the radius wide; each element's candidates in the 27 cells around
// it). Throws std::invalid_argument for a radius that is not finite and > 0.
NonlocalWeights nonlocal_weights(const Vec3Array& reference, const std::vector<std::uint8_t>& phase,
                                 const std::vector<double>& volume, double radius);

// The rule's per-engine data (the weights) and per-check scratch; not state.
class NonlocalStress {
 public:
  NonlocalStress() = default;
  // For the engine's elements (reference positions, phases), volumes Omega_i and materials.
  NonlocalStress(const ElementStore& el, const std::vector<double>& volume, const std::vector<Material>& materials,
                 double radius);

  // Appends to `triggered`, in ascending order, the elements whose averaged hydrostatic stress
  // reaches their phase's sigma_f_mu. virial_sum[e] = sum_j r_ej . f_ej (the bond pass's gather)
  // and virial_limit[e] = 6 Omega_e sigma_f as the engine holds them. When no element's own
  // hydrostatic stress is within a relative 1e-9 of its phase's sigma_f, no average can reach it
  // (an average is a convex combination): the check is skipped. Otherwise only the elements
  // within the radius of such an element are averaged.
  void trigger(const double* virial_sum, const std::vector<double>& virial_limit, std::vector<Index>& triggered,
               ThreadTeam& team, int threads);
  // The averaged hydrostatic stress of e [Pa] as the last trigger() that averaged computed it
  // (e triggered there).
  double hydrostatic(Index e) const { return average_[e]; }
  // The averaged equivalent stress tensor of e: sum_j a_ej stress(j), each stress(j) computed
  // once per trigger() (stress: Index -> Mat3, the engine's element_stress).
  template <class Stress>
  Mat3 averaged_stress(Index e, Stress&& stress) {
    Mat3 s = Mat3::Zero();
    for (std::uint32_t k = weights_.offset[e]; k < weights_.offset[e + 1]; ++k) {
      const Index j = weights_.neighbour[k];
      if (stamp_[j] != check_) {
        tensor_[j] = stress(j);
        stamp_[j] = check_;
      }
      s += weights_.weight[k] * tensor_[j];
    }
    return s;
  }
  const NonlocalWeights& weights() const { return weights_; }
  // How many trigger() calls averaged, and how many the bound skipped (not state: counts of this
  // engine's calls, for measurements).
  std::uint64_t averaged_checks() const { return averaged_checks_; }
  std::uint64_t skipped_checks() const { return skipped_checks_; }
  // The elements averaged, summed over the checks.
  std::uint64_t averaged_elements() const { return averaged_elements_; }
  std::size_t memory_bytes() const;

 private:
  NonlocalWeights weights_;
  std::vector<std::uint8_t> phase_;
  std::vector<double> sigma_f_;       // per phase [Pa], inf: never breaks
  std::vector<double> volume_;        // Omega_i [m^3]
  std::vector<double> own_;           // scratch: each element's own hydrostatic stress [Pa]
  std::vector<double> average_;       // scratch: the averaged one [Pa] (breakable phases)
  std::vector<Index> hot_;            // scratch: the elements whose own stress is near sigma_f
  std::vector<std::uint8_t> candidate_;  // scratch: 0 not averaged, 1 averaged, 2 reached sigma_f
  std::vector<Mat3> tensor_;          // scratch: element stresses computed in this check
  std::vector<std::uint32_t> stamp_;  // the check that computed tensor_[j]
  std::uint32_t check_ = 0;
  std::uint64_t averaged_checks_ = 0, skipped_checks_ = 0, averaged_elements_ = 0;
};

}  // namespace dem
