// Analytic references for a two-phase isotropic material (André et al. 2017, §2.2 and §3):
// Hashin–Shtrikman bounds on the elastic moduli, Levin's CTE bounds, and Selsing's
// residual interface pressure around a single spherical inclusion. Pure functions, no I/O.
#pragma once

namespace dem {

// One isotropic linear-elastic phase.
struct IsotropicPhase {
  double E_Pa = 0.0;         // Young's modulus
  double nu = 0.0;           // Poisson's ratio
  double alpha_per_K = 0.0;  // linear thermal expansion coefficient
  double bulk() const;       // K = E / (3 (1 - 2 nu))
  double shear() const;      // G = E / (2 (1 + nu))
};

// Lower and upper bounds of the apparent moduli and CTE of the composite.
struct HashinShtrikman {
  double K_lower_Pa, K_upper_Pa;
  double G_lower_Pa, G_upper_Pa;
  double E_lower_Pa, E_upper_Pa;
  double alpha_lower_per_K, alpha_upper_per_K;
};

// Hashin–Shtrikman bounds, eq. (4)-(9), for `inclusion_fraction` = v_p in [0, 1] (v_m = 1 - v_p);
// CTE bounds by Levin's relation applied to the two bulk-modulus bounds. Whichever phase is the
// stiffer, *_lower <= *_upper. Throws std::invalid_argument on a fraction outside [0, 1], a
// non-positive E or nu outside (-1, 0.5).
HashinShtrikman hashin_shtrikman(const IsotropicPhase& matrix, const IsotropicPhase& inclusion,
                                 double inclusion_fraction);

// Hashin–Shtrikman bounds on the effective heat conductivity of an isotropic two-phase
// material (Hashin & Shtrikman, J. Appl. Phys. 33, 3125, 1962), the same form as eq. (4):
//   k = k_1 + v_2 / (1 / (k_2 - k_1) + v_1 / (3 k_1)),
// with phase 1 the less conductive for the lower bound and the more conductive for the upper.
// Throws std::invalid_argument on a fraction outside [0, 1] or a conductivity <= 0.
struct ConductivityBounds {
  double lower_W_per_m_K, upper_W_per_m_K;
};
ConductivityBounds hashin_shtrikman_conductivity(double k_matrix, double k_inclusion, double inclusion_fraction);

// Selsing's hydrostatic pressure at the interface of a single spherical inclusion, eq. (2):
//   p = (alpha_m - alpha_p) dT ((1 + nu_m) / (2 E_m) + (1 - 2 nu_p) / E_p)^-1
// with dT = delta_T_K the COOLING MAGNITUDE T_initial - T_final (T_hot - T_cold), positive on
// cooling. So p > 0 (inclusion compressed) on cooling when alpha_m > alpha_p.
double selsing_pressure(const IsotropicPhase& matrix, const IsotropicPhase& inclusion, double delta_T_K);

// Interface stresses in the matrix from Selsing's pressure, eq. (3).
struct SelsingStresses {
  double p_Pa;           // interface pressure, eq. (2)
  double sigma_rad_Pa;   // radial stress = -p
  double sigma_orth_Pa;  // orthoradial (hoop) stress = p / 2
};
SelsingStresses selsing_stresses(const IsotropicPhase& matrix, const IsotropicPhase& inclusion, double delta_T_K);

// Table 1 of the paper: borosilicate glass matrix and alumina inclusions.
IsotropicPhase table1_glass();    // E = 72 GPa, nu = 0.23, alpha = 11.6e-6 /K
IsotropicPhase table1_alumina();  // E = 340 GPa, nu = 0.24, alpha = 7.6e-6 /K

}  // namespace dem
