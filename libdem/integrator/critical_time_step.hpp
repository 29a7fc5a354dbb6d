// The critical time step of eq. (10)-(12): dt = min(t_os) / k, k >= 2 pi, with
// t_os = sqrt(M_ij / K_ij), K_ij = E S / l (eq. 11) and M_ij = M_i M_j / (M_i + M_j) (eq. 12).
// The rotational modes of each beam are checked too: bending with stiffness 6 E I / l
// against the smaller end inertia (both ends turning together, the stiffest bending mode
// of a pair), and twist G J / l against the reduced inertia.
#pragma once

#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"

#include <string>

namespace dem {

struct CriticalTimeStep {
  double t_os_min_s = 0;      // smallest oscillation period over all modes and bonds [s]
  double axial_s = 0;         // smallest axial t_os [s]
  double rotational_s = 0;    // smallest bending or twist t_os [s]
  double dt_s = 0;            // t_os_min / k [s]
  std::string governing;      // "axial", "bending" or "twist"
};

// Critical time step of the intact bonds for safety factor k (>= 2 pi; throws otherwise).
CriticalTimeStep critical_time_step(const ElementStore& el, const BondStore& bonds, double k);

}  // namespace dem
