// The softening failure rule: onset as the paper's (eq. 14, an element's hydrostatic stress
// against sigma_f_mu, so that the calibration keeps its meaning), but the tensile half of the
// element's bonds (eq. 15) enters a softening law instead of breaking at once. Each bond in the
// law carries the undamaged beam's force, moments and virial times 1 - d, d in [0, 1] growing
// only, and breaks (as under the paper's rule: counted in broken_bonds and S_c) at d = 1.
//
// The law is linear softening in the bond's energy-equivalent opening w = sqrt(2 U / k_axial),
// U the undamaged beam's elastic energy (tension, bending and torsion; in pure tension w is the
// elongation): with kappa the largest w since the bond entered,
//   1 - d = 1                                           for kappa <= kappa_0,
//   1 - d = kappa_0 (delta_f - kappa) / (kappa (delta_f - kappa_0))  between,
//   1 - d = 0                                           for kappa >= delta_f,
// so that the equivalent force (1 - d) k_axial w falls linearly from k_axial kappa_0 at kappa_0
// to 0 at delta_f. The energy dissipated up to d = 1, the integral of U dd, is
// k_axial kappa_0 delta_f / 2 on any path on which d grows; delta_f is set so that it equals
// G_f A, A the bond's facet area (the crack surface it stands for: crack-band regularisation by
// the facet):
//   kappa_0 = max(w at entry, sigma_f A / k_axial),   delta_f = 2 G_f A / (k_axial kappa_0).
// The floor sigma_f A / k_axial is the opening at which the bond's traction on its facet is
// sigma_f: a bond that enters lightly loaded (nearly parallel to the crack plane) first loads
// elastically to that traction instead of holding a near-zero force to an unbounded delta_f.
// sigma_f and G_f are those of the element whose criterion put the bond in the law. Where
// delta_f <= kappa_0 (a facet too large for G_f: G_f A below the energy at the peak) the bond
// breaks at once, as under the paper's rule, dissipating its energy at the peak instead.
//
// d is updated after each force evaluation from that evaluation's positions, and acts from the
// next one on (as a break does). A frozen sample (breaking off) keeps its bonds' d.
#pragma once

#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"
#include "thermodem/core/material.hpp"
#include "thermodem/failure/failure.hpp"

#include <vector>

namespace dem {

// 1 - d of the law above, for openings kappa_0 (peak), delta_f (final) and kappa (largest);
// 0 whatever kappa where delta_f <= kappa_0.
double softening_keep(double peak_opening, double final_opening, double max_opening);
// The share of the bond's fracture energy G_f A the law has dissipated at kappa (largest):
// the integral of U dd from kappa_0 to kappa over its value to d = 1, k_axial kappa_0 delta_f / 2.
// With U = k_axial kappa^2 / 2 on the loading path and dd/dkappa = kappa_0 delta_f / (kappa^2
// (delta_f - kappa_0)) the integrand is constant, so the share is linear in the opening:
//   (kappa - kappa_0) / (delta_f - kappa_0), clamped to [0, 1];
// 1 where delta_f <= kappa_0 (the bond breaks at once).
double softening_dissipated_share(double peak_opening, double final_opening, double max_opening);

// Bond b's energy-equivalent opening sqrt(2 U / k_axial) at dT [m], U its undamaged energy.
double equivalent_opening(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT);
// The same with the bond's constants given (kept_bond_constants()'s).
double equivalent_opening(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                          double dT);

// Per bond in the law, in the list's order: what softening_openings() stages and returns
// (kept between calls, so that a step allocates nothing once the list stops growing).
struct SofteningScratch {
  std::vector<std::int64_t> i, j, b, cls;
  std::vector<double> offset;
  std::vector<double> opening;      // the bond's equivalent_opening() at dT
  std::vector<std::uint64_t> redo;  // the kernel's: all ones where equivalent_opening() itself did it

  std::size_t memory_bytes() const {
    return (i.capacity() + j.capacity() + b.capacity() + cls.capacity() + redo.capacity()) * 8 +
           (offset.capacity() + opening.capacity()) * sizeof(double);
  }
};

// Every bond in the law's equivalent_opening() at dT into s.opening, with the same bits, vectorised
// across the bonds (failure/softening_openings.cpp): the beam's kinematics and energy alone on
// each lane, with the twist polynomial; the rare bond beyond its range by equivalent_opening().
void softening_openings(const ElementStore& el, const BondStore& bonds, double dT, SofteningScratch& s);

// The softening rule's part of a failure check, after a force evaluation at dT: the tensile
// halves of the triggered elements (with their principal directions) enter the law, every bond
// in the law takes its opening into its history and its d, and those at d = 1 break, one event
// each in `log` (element, position and hydrostatic stress those of the element that put it in
// the law, now). `virial_sum` and `volume` are the engine's per-element eq. (14) sums and
// Omega_i. Returns the number broken.
struct SofteningStep {
  const std::vector<Index>& triggered;
  const std::vector<Vec3>& directions;
  const std::vector<Material>& materials;
  const double* virial_sum;
  const double* volume;
  double dT;
  std::uint64_t iteration;
  double temperature_K;
  SofteningScratch& scratch;
};
std::size_t soften(const ElementStore& el, BondStore& bonds, const Adjacency& adj, const SofteningStep& step,
                   std::vector<BreakEvent>& log);

// Every entry's `keep` from its openings (an engine restored from a state derives them).
void derive_softening_keep(BondState& bonds);

}  // namespace dem
