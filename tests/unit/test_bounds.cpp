// Hashin–Shtrikman / Levin bounds and Selsing's pressure (André et al. 2017, eq. 2-9, Table 1),
// checked against hand evaluations written out here independently of libdem/analysis.
#include "thermodem/analysis/bounds.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

using dem::HashinShtrikman;
using dem::IsotropicPhase;

namespace {

double young(double K, double G) { return 9.0 * K * G / (3.0 * K + G); }

}  // namespace

TEST_CASE("Table 1 phases and their bulk and shear moduli", "[bounds]") {
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  CHECK(g.E_Pa == 72e9);
  CHECK(g.nu == 0.23);
  CHECK(g.alpha_per_K == 11.6e-6);
  CHECK(a.E_Pa == 340e9);
  CHECK(a.nu == 0.24);
  CHECK(a.alpha_per_K == 7.6e-6);
  // K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)):
  CHECK(g.bulk() == Approx(72e9 / 1.62).epsilon(1e-14));    // 44.444 GPa
  CHECK(g.shear() == Approx(72e9 / 2.46).epsilon(1e-14));   // 29.268 GPa
  CHECK(a.bulk() == Approx(340e9 / 1.56).epsilon(1e-14));   // 217.949 GPa
  CHECK(a.shear() == Approx(340e9 / 2.48).epsilon(1e-14));  // 137.097 GPa
}

TEST_CASE("HS bounds at vp 0.3 match a step by step hand evaluation of eq. 4 to 9", "[bounds]") {
  const double vp = 0.3, vm = 0.7;
  const double Km = 72e9 / 1.62, Gm = 72e9 / 2.46;
  const double Kp = 340e9 / 1.56, Gp = 340e9 / 2.48;

  // Eq. (4), matrix as reference, written literally.
  const double k4_inv_dk = 1.0 / (Kp - Km);
  const double k4_term = 3.0 * vm / (3.0 * Km + 4.0 * Gm);
  const double K_minus = Km + vp / (k4_inv_dk + k4_term);
  // Eq. (5), inclusion as reference.
  const double k5_inv_dk = 1.0 / (Km - Kp);
  const double k5_term = 3.0 * vp / (3.0 * Kp + 4.0 * Gp);
  const double K_plus = Kp + vm / (k5_inv_dk + k5_term);
  // Eq. (6).
  const double g6_inv_dg = 1.0 / (Gp - Gm);
  const double g6_term = 6.0 * (Km + 2.0 * Gm) * vm / (5.0 * Gm * (3.0 * Km + 4.0 * Gm));
  const double G_minus = Gm + vp / (g6_inv_dg + g6_term);
  // Eq. (7).
  const double g7_inv_dg = 1.0 / (Gm - Gp);
  const double g7_term = 6.0 * (Kp + 2.0 * Gp) * vp / (5.0 * Gp * (3.0 * Kp + 4.0 * Gp));
  const double G_plus = Gp + vm / (g7_inv_dg + g7_term);
  // Eq. (8), (9).
  const double E_minus = 9.0 * K_minus * G_minus / (3.0 * K_minus + G_minus);
  const double E_plus = 9.0 * K_plus * G_plus / (3.0 * K_plus + G_plus);
  // Levin: alpha = alpha_m + (alpha_p - alpha_m) (1/K - 1/K_m) / (1/K_p - 1/K_m).
  const double am = 11.6e-6, ap = 7.6e-6;
  const double alpha_at_Kminus = am + (ap - am) * (1.0 / K_minus - 1.0 / Km) / (1.0 / Kp - 1.0 / Km);
  const double alpha_at_Kplus = am + (ap - am) * (1.0 / K_plus - 1.0 / Km) / (1.0 / Kp - 1.0 / Km);

  // Plausibility of the hand values themselves (glass softer than alumina: eq. 4 is the lower).
  REQUIRE(K_minus < K_plus);
  REQUIRE(G_minus < G_plus);
  CHECK(E_minus == Approx(106.894e9).epsilon(1e-5));  // checked separately in Python
  CHECK(E_plus == Approx(127.183e9).epsilon(1e-5));

  const HashinShtrikman hs = dem::hashin_shtrikman(dem::table1_glass(), dem::table1_alumina(), 0.3);
  CHECK(hs.K_lower_Pa == Approx(K_minus).epsilon(1e-12));
  CHECK(hs.K_upper_Pa == Approx(K_plus).epsilon(1e-12));
  CHECK(hs.G_lower_Pa == Approx(G_minus).epsilon(1e-12));
  CHECK(hs.G_upper_Pa == Approx(G_plus).epsilon(1e-12));
  CHECK(hs.E_lower_Pa == Approx(E_minus).epsilon(1e-12));
  CHECK(hs.E_upper_Pa == Approx(E_plus).epsilon(1e-12));
  // A stiffer composite expands less: the upper K bound gives the lower CTE.
  CHECK(hs.alpha_lower_per_K == Approx(alpha_at_Kplus).epsilon(1e-12));
  CHECK(hs.alpha_upper_per_K == Approx(alpha_at_Kminus).epsilon(1e-12));
}

TEST_CASE("HS bounds at the fractions 0 and 1 are the pure phases exactly", "[bounds]") {
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  const HashinShtrikman h0 = dem::hashin_shtrikman(g, a, 0.0);
  CHECK(h0.K_lower_Pa == g.bulk());
  CHECK(h0.K_upper_Pa == g.bulk());
  CHECK(h0.G_lower_Pa == g.shear());
  CHECK(h0.G_upper_Pa == g.shear());
  CHECK(h0.E_lower_Pa == g.E_Pa);
  CHECK(h0.E_upper_Pa == g.E_Pa);
  CHECK(h0.alpha_lower_per_K == g.alpha_per_K);
  CHECK(h0.alpha_upper_per_K == g.alpha_per_K);
  const HashinShtrikman h1 = dem::hashin_shtrikman(g, a, 1.0);
  CHECK(h1.K_lower_Pa == a.bulk());
  CHECK(h1.K_upper_Pa == a.bulk());
  CHECK(h1.G_lower_Pa == a.shear());
  CHECK(h1.G_upper_Pa == a.shear());
  CHECK(h1.E_lower_Pa == a.E_Pa);
  CHECK(h1.E_upper_Pa == a.E_Pa);
  CHECK(h1.alpha_lower_per_K == a.alpha_per_K);
  CHECK(h1.alpha_upper_per_K == a.alpha_per_K);
  // Close to the ends the formulas tend continuously to the phases (Levin included).
  const HashinShtrikman e0 = dem::hashin_shtrikman(g, a, 1e-12);
  const HashinShtrikman e1 = dem::hashin_shtrikman(g, a, 1.0 - 1e-12);
  CHECK(e0.E_lower_Pa == Approx(g.E_Pa).epsilon(1e-9));
  CHECK(e0.E_upper_Pa == Approx(g.E_Pa).epsilon(1e-9));
  CHECK(e0.alpha_lower_per_K == Approx(g.alpha_per_K).epsilon(1e-9));
  CHECK(e0.alpha_upper_per_K == Approx(g.alpha_per_K).epsilon(1e-9));
  CHECK(e1.E_lower_Pa == Approx(a.E_Pa).epsilon(1e-9));
  CHECK(e1.E_upper_Pa == Approx(a.E_Pa).epsilon(1e-9));
  CHECK(e1.alpha_lower_per_K == Approx(a.alpha_per_K).epsilon(1e-9));
  CHECK(e1.alpha_upper_per_K == Approx(a.alpha_per_K).epsilon(1e-9));
}

TEST_CASE("HS bounds are ordered and monotonic in fraction and inside Voigt and Reuss", "[bounds]") {
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  const double Km = g.bulk(), Gm = g.shear(), Kp = a.bulk(), Gp = a.shear();
  HashinShtrikman prev = dem::hashin_shtrikman(g, a, 0.0);
  for (int i = 1; i <= 100; ++i) {
    const double vp = 0.01 * i, vm = 1.0 - vp;
    const HashinShtrikman hs = dem::hashin_shtrikman(g, a, vp);
    INFO("vp = " << vp);
    CHECK(hs.K_lower_Pa <= hs.K_upper_Pa);
    CHECK(hs.G_lower_Pa <= hs.G_upper_Pa);
    CHECK(hs.E_lower_Pa <= hs.E_upper_Pa);
    CHECK(hs.alpha_lower_per_K <= hs.alpha_upper_per_K);
    // Stiffer alumina, lower CTE: moduli grow and CTE falls with the fraction.
    CHECK(hs.K_lower_Pa > prev.K_lower_Pa);
    CHECK(hs.K_upper_Pa > prev.K_upper_Pa);
    CHECK(hs.G_lower_Pa > prev.G_lower_Pa);
    CHECK(hs.G_upper_Pa > prev.G_upper_Pa);
    CHECK(hs.E_lower_Pa > prev.E_lower_Pa);
    CHECK(hs.E_upper_Pa > prev.E_upper_Pa);
    CHECK(hs.alpha_lower_per_K < prev.alpha_lower_per_K);
    CHECK(hs.alpha_upper_per_K < prev.alpha_upper_per_K);
    // Voigt (arithmetic) and Reuss (harmonic) bounds.
    const double K_voigt = vm * Km + vp * Kp, K_reuss = 1.0 / (vm / Km + vp / Kp);
    const double G_voigt = vm * Gm + vp * Gp, G_reuss = 1.0 / (vm / Gm + vp / Gp);
    const double tol = 1e-9 * Kp;
    CHECK(hs.K_lower_Pa >= K_reuss - tol);
    CHECK(hs.K_upper_Pa <= K_voigt + tol);
    CHECK(hs.G_lower_Pa >= G_reuss - tol);
    CHECK(hs.G_upper_Pa <= G_voigt + tol);
    CHECK(hs.E_lower_Pa >= young(K_reuss, G_reuss) - tol);
    CHECK(hs.E_upper_Pa <= young(K_voigt, G_voigt) + tol);
    // The CTE bounds lie between the phase CTEs.
    CHECK(hs.alpha_lower_per_K >= a.alpha_per_K - 1e-18);
    CHECK(hs.alpha_upper_per_K <= g.alpha_per_K + 1e-18);
    prev = hs;
  }
}

TEST_CASE("HS bounds with a stiffer matrix still give lower below upper", "[bounds]") {
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  const HashinShtrikman swapped = dem::hashin_shtrikman(a, g, 0.7);
  const HashinShtrikman direct = dem::hashin_shtrikman(g, a, 0.3);
  // The same composite described from the other phase: identical bounds.
  CHECK(swapped.K_lower_Pa == Approx(direct.K_lower_Pa).epsilon(1e-12));
  CHECK(swapped.K_upper_Pa == Approx(direct.K_upper_Pa).epsilon(1e-12));
  CHECK(swapped.G_lower_Pa == Approx(direct.G_lower_Pa).epsilon(1e-12));
  CHECK(swapped.G_upper_Pa == Approx(direct.G_upper_Pa).epsilon(1e-12));
  CHECK(swapped.E_lower_Pa == Approx(direct.E_lower_Pa).epsilon(1e-12));
  CHECK(swapped.E_upper_Pa == Approx(direct.E_upper_Pa).epsilon(1e-12));
  CHECK(swapped.alpha_lower_per_K == Approx(direct.alpha_lower_per_K).epsilon(1e-12));
  CHECK(swapped.alpha_upper_per_K == Approx(direct.alpha_upper_per_K).epsilon(1e-12));
}

TEST_CASE("HS bounds with equal moduli are finite and collapse", "[bounds]") {
  const IsotropicPhase m{100e9, 0.25, 10e-6}, p{100e9, 0.25, 4e-6};
  const HashinShtrikman hs = dem::hashin_shtrikman(m, p, 0.4);
  CHECK(hs.K_lower_Pa == m.bulk());
  CHECK(hs.K_upper_Pa == m.bulk());
  CHECK(hs.G_lower_Pa == m.shear());
  CHECK(hs.G_upper_Pa == m.shear());
  CHECK(hs.E_lower_Pa == Approx(100e9).epsilon(1e-12));
  CHECK(hs.E_upper_Pa == Approx(100e9).epsilon(1e-12));
  // Equal bulk moduli: Levin reduces to the rule of mixtures 0.6 * 10e-6 + 0.4 * 4e-6 = 7.6e-6.
  CHECK(hs.alpha_lower_per_K == Approx(7.6e-6).epsilon(1e-12));
  CHECK(hs.alpha_upper_per_K == Approx(7.6e-6).epsilon(1e-12));
  // Equal bulk moduli but different shear moduli (different nu).
  const IsotropicPhase q{120e9, 0.3, 4e-6};
  const IsotropicPhase r{q.bulk() * 3.0 * (1.0 - 2.0 * 0.2), 0.2, 10e-6};
  const HashinShtrikman h2 = dem::hashin_shtrikman(r, q, 0.5);
  CHECK(std::isfinite(h2.E_lower_Pa));
  CHECK(std::isfinite(h2.alpha_lower_per_K));
  CHECK(h2.G_lower_Pa < h2.G_upper_Pa);
  CHECK(h2.alpha_lower_per_K == Approx(7e-6).epsilon(1e-9));
}

TEST_CASE("HS bounds reject bad input", "[bounds]") {
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  CHECK_THROWS_AS(dem::hashin_shtrikman(g, a, -0.1), std::invalid_argument);
  CHECK_THROWS_AS(dem::hashin_shtrikman(g, a, 1.1), std::invalid_argument);
  CHECK_THROWS_AS(dem::hashin_shtrikman(g, a, std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(dem::hashin_shtrikman({0.0, 0.2, 1e-6}, a, 0.3), std::invalid_argument);
  CHECK_THROWS_AS(dem::hashin_shtrikman(g, {340e9, 0.5, 1e-6}, 0.3), std::invalid_argument);
  CHECK_THROWS_AS(dem::hashin_shtrikman(g, {340e9, -1.0, 1e-6}, 0.3), std::invalid_argument);
}

TEST_CASE("Selsing pressure for Table 1 and a 430 K cooling", "[bounds]") {
  // Eq. (2) by hand: (1 + 0.23) / (2 * 72e9) = 8.5417e-12 /Pa, (1 - 0.48) / 340e9 = 1.5294e-12 /Pa,
  // sum 1.007115e-11 /Pa, inverse 99.294 GPa; times 4e-6 /K * 430 K: p = 170.79 MPa (0.171 GPa, not 0.9 GPa).
  const double compliance = 1.23 / 144e9 + 0.52 / 340e9;
  const double p_hand = 4e-6 * 430.0 / compliance;
  CHECK(p_hand == Approx(170.786e6).epsilon(1e-4));
  const IsotropicPhase g = dem::table1_glass(), a = dem::table1_alumina();
  CHECK(dem::selsing_pressure(g, a, 430.0) == Approx(p_hand).epsilon(1e-12));
  CHECK(dem::selsing_pressure(g, a, 1.0) == Approx(p_hand / 430.0).epsilon(1e-12));
  // Cooling with alpha_m > alpha_p compresses the inclusion: p > 0, and eq. (3).
  const dem::SelsingStresses s = dem::selsing_stresses(g, a, 430.0);
  CHECK(s.p_Pa > 0.0);
  CHECK(s.p_Pa == Approx(p_hand).epsilon(1e-12));
  CHECK(s.sigma_rad_Pa == Approx(-p_hand).epsilon(1e-12));
  CHECK(s.sigma_orth_Pa == Approx(p_hand / 2.0).epsilon(1e-12));
  // No mismatch, no pressure; heating reverses the sign.
  CHECK(dem::selsing_pressure(g, g, 430.0) == 0.0);
  CHECK(dem::selsing_pressure(g, a, -430.0) == Approx(-p_hand).epsilon(1e-12));
}
