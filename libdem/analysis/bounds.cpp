// Hashin–Shtrikman / Levin bounds and Selsing's pressure (André et al. 2017, §2.2 and §3).
#include "thermodem/analysis/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dem {

double IsotropicPhase::bulk() const { return E_Pa / (3.0 * (1.0 - 2.0 * nu)); }
double IsotropicPhase::shear() const { return E_Pa / (2.0 * (1.0 + nu)); }

namespace {

void check_phase(const IsotropicPhase& ph, const char* what) {
  if (!(std::isfinite(ph.E_Pa) && ph.E_Pa > 0.0))
    throw std::invalid_argument(std::string(what) + ": Young's modulus must be positive, got " +
                                std::to_string(ph.E_Pa) + " Pa");
  if (!(ph.nu > -1.0 && ph.nu < 0.5))
    throw std::invalid_argument(std::string(what) + ": Poisson's ratio must lie in (-1, 0.5), got " +
                                std::to_string(ph.nu));
  if (!std::isfinite(ph.alpha_per_K)) throw std::invalid_argument(std::string(what) + ": CTE must be finite");
}

// The common shape of eq. (4)-(7): X_ref + v_other / (1 / (X_other - X_ref) + c), with c >= 0.
// Multiplying numerator and denominator by d = X_other - X_ref gives the identical value
//   X_ref + v_other d / (1 + c d),
// which is finite for d = 0 (equal moduli: the bound is X_ref) and whose denominator
// 1 + c d > 0 for positive moduli (e.g. for eq. 4: (3 v_p K_m + 3 v_m K_p + 4 G_m) / (3 K_m + 4 G_m)).
double hs_form(double x_ref, double x_other, double v_other, double c) {
  const double d = x_other - x_ref;
  return x_ref + v_other * d / (1.0 + c * d);
}

// Eq. (8)-(9): E = 9 K G / (3 K + G).
double young(double K, double G) { return 9.0 * K * G / (3.0 * K + G); }

// Levin's relation for a two-phase isotropic composite with apparent bulk modulus K:
//   alpha* = alpha_m + (alpha_p - alpha_m) (1/K - 1/K_m) / (1/K_p - 1/K_m).
// Written with t = (K - K_m) / (K_p - K_m), the same ratio is exactly t K_p / K, and for the HS forms
// t is known without cancellation: t = v_p / (1 + c d) for eq. (4), t = 1 - v_m / (1 - c' d) for
// eq. (5) (d = K_p - K_m). For equal bulk moduli (d = 0) t = v_p and K = K_p, which is the rule of
// mixtures v_m alpha_m + v_p alpha_p, and nearly equal moduli stay well conditioned.
double levin(double K, double t, double Kp, double am, double ap) { return am + (ap - am) * t * Kp / K; }

}  // namespace

ConductivityBounds hashin_shtrikman_conductivity(double k_matrix, double k_inclusion, double inclusion_fraction) {
  if (!(inclusion_fraction >= 0.0 && inclusion_fraction <= 1.0))
    throw std::invalid_argument("inclusion volume fraction must lie in [0, 1], got " +
                                std::to_string(inclusion_fraction));
  if (!(k_matrix > 0 && k_inclusion > 0 && std::isfinite(k_matrix) && std::isfinite(k_inclusion)))
    throw std::invalid_argument("conductivities must be finite and positive");
  const double vp = inclusion_fraction, vm = 1.0 - vp;
  const double around_matrix = hs_form(k_matrix, k_inclusion, vp, vm / (3.0 * k_matrix));
  const double around_inclusion = hs_form(k_inclusion, k_matrix, vm, vp / (3.0 * k_inclusion));
  return {std::min(around_matrix, around_inclusion), std::max(around_matrix, around_inclusion)};
}

HashinShtrikman hashin_shtrikman(const IsotropicPhase& matrix, const IsotropicPhase& inclusion,
                                 double inclusion_fraction) {
  check_phase(matrix, "matrix");
  check_phase(inclusion, "inclusion");
  if (!(inclusion_fraction >= 0.0 && inclusion_fraction <= 1.0))
    throw std::invalid_argument("inclusion volume fraction must lie in [0, 1], got " +
                                std::to_string(inclusion_fraction));
  const double vp = inclusion_fraction, vm = 1.0 - vp;
  const double Km = matrix.bulk(), Gm = matrix.shear();
  const double Kp = inclusion.bulk(), Gp = inclusion.shear();

  // The pure phases, returned exactly (no round-off through the formulas).
  if (vp == 0.0 || vp == 1.0) {
    const IsotropicPhase& ph = vp == 0.0 ? matrix : inclusion;
    const double K = ph.bulk(), G = ph.shear();
    return {K, K, G, G, ph.E_Pa, ph.E_Pa, ph.alpha_per_K, ph.alpha_per_K};
  }

  // Eq. (4): matrix as reference:  K_m + v_p / (1/(K_p - K_m) + 3 v_m / (3 K_m + 4 G_m)).
  const double dK = Kp - Km;
  const double c4 = 3.0 * vm / (3.0 * Km + 4.0 * Gm);
  const double K_mref = hs_form(Km, Kp, vp, c4);
  // Eq. (5): inclusion as reference:  K_p + v_m / (1/(K_m - K_p) + 3 v_p / (3 K_p + 4 G_p)).
  const double c5 = 3.0 * vp / (3.0 * Kp + 4.0 * Gp);
  const double K_pref = hs_form(Kp, Km, vm, c5);
  // (K - K_m) / (K_p - K_m) for both, for Levin's relation below.
  const double t_mref = vp / (1.0 + c4 * dK);
  const double t_pref = 1.0 - vm / (1.0 - c5 * dK);
  // Eq. (6): G_m + v_p / (1/(G_p - G_m) + 6 (K_m + 2 G_m) v_m / (5 G_m (3 K_m + 4 G_m))).
  const double G_mref = hs_form(Gm, Gp, vp, 6.0 * (Km + 2.0 * Gm) * vm / (5.0 * Gm * (3.0 * Km + 4.0 * Gm)));
  // Eq. (7): G_p + v_m / (1/(G_m - G_p) + 6 (K_p + 2 G_p) v_p / (5 G_p (3 K_p + 4 G_p))).
  const double G_pref = hs_form(Gp, Gm, vm, 6.0 * (Kp + 2.0 * Gp) * vp / (5.0 * Gp * (3.0 * Kp + 4.0 * Gp)));

  // The paper's "-" (eq. 4, 6) and "+" (eq. 5, 7) hold for a softer matrix; in general the
  // stiffer-reference expression is the upper bound, so take min and max.
  HashinShtrikman hs{};
  hs.K_lower_Pa = std::min(K_mref, K_pref);
  hs.K_upper_Pa = std::max(K_mref, K_pref);
  hs.G_lower_Pa = std::min(G_mref, G_pref);
  hs.G_upper_Pa = std::max(G_mref, G_pref);
  // Eq. (8)-(9); E(K, G) increases in both K and G, so the bound pairs give the E bounds.
  hs.E_lower_Pa = young(hs.K_lower_Pa, hs.G_lower_Pa);
  hs.E_upper_Pa = young(hs.K_upper_Pa, hs.G_upper_Pa);
  // CTE bounds: Levin's relation at the two bulk-modulus bounds.
  const double a1 = levin(K_mref, t_mref, Kp, matrix.alpha_per_K, inclusion.alpha_per_K);
  const double a2 = levin(K_pref, t_pref, Kp, matrix.alpha_per_K, inclusion.alpha_per_K);
  hs.alpha_lower_per_K = std::min(a1, a2);
  hs.alpha_upper_per_K = std::max(a1, a2);
  return hs;
}

double selsing_pressure(const IsotropicPhase& matrix, const IsotropicPhase& inclusion, double delta_T_K) {
  check_phase(matrix, "matrix");
  check_phase(inclusion, "inclusion");
  // Eq. (2), dT = T_initial - T_final (> 0 on cooling).
  const double compliance = (1.0 + matrix.nu) / (2.0 * matrix.E_Pa) + (1.0 - 2.0 * inclusion.nu) / inclusion.E_Pa;
  return (matrix.alpha_per_K - inclusion.alpha_per_K) * delta_T_K / compliance;
}

SelsingStresses selsing_stresses(const IsotropicPhase& matrix, const IsotropicPhase& inclusion, double delta_T_K) {
  const double p = selsing_pressure(matrix, inclusion, delta_T_K);
  return {p, -p, 0.5 * p};  // eq. (3)
}

IsotropicPhase table1_glass() { return {72e9, 0.23, 11.6e-6}; }
IsotropicPhase table1_alumina() { return {340e9, 0.24, 7.6e-6}; }

}  // namespace dem
