// Macroscopic measurements on a cubic sample (paper section 4.6.1 and 5.1).
#pragma once

#include "thermodem/engine/engine.hpp"

namespace dem {

struct BoxProbe {
  Vec3 length;       // L_x, L_y, L_z from the face sets, eq. (18)-(20) [m]
  Vec3 force_minus;  // F_a- = sum over S_a- of f_i . a, eq. (25) [N]
  Vec3 force_plus;   // F_a+, eq. (26) [N]
  Vec3 stress;       // sigma_aa = (F_a- - F_a+) / 2 / (area normal to a), eq. (28)-(29) [Pa]
};

// Box lengths, face forces and normal stresses of the current state.
BoxProbe probe_box(const Engine& engine);

// Largest bond-force magnitude sum |f_i| over the elements [N] (zero at equilibrium).
double max_element_force(const Engine& engine);
// max_element_force() over the mean force a bond would carry with its thermal elongation at the
// current T fully blocked (mean k_axial l0 |alpha (T - T0)|); 0 at T = T0. A sample at rest
// under its thermal load is at well below 1e-2 (docs/reliability.md).
double residual_force_ratio(const Engine& engine);

// Mean over the elements of one phase of their hydrostatic stress (1/3) tr sigma_i (eq. 13),
// tension positive [Pa]; NaN (no value: null in summary.json) when the phase has no element.
double mean_hydrostatic_stress(const Engine& engine, Phase phase);

// The same over the core of a phase: its elements all of whose bonds join two elements of
// that phase (no interface bond), away from the rim where the field changes across the
// interface; NaN when there is none.
double mean_core_hydrostatic_stress(const Engine& engine, Phase phase);

// Largest axial bond force magnitude [N].
double max_bond_force(const Engine& engine);

}  // namespace dem
