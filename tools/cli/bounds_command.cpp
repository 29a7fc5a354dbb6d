// `thermodem bounds`: Hashin–Shtrikman bounds (E, K, G, CTE) and Selsing's interface pressure
// for a two-phase material; defaults to Table 1 (glass matrix, alumina inclusions).
#include "cli/commands.hpp"
#include "driver/bounds_table.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace thermodem {
namespace {

struct BoundsArgs {
  dem::IsotropicPhase matrix = dem::table1_glass();
  dem::IsotropicPhase inclusion = dem::table1_alumina();
  std::optional<double> fraction;
  double delta_T_K = kBoundsDefaultDeltaT_K;
  bool json = false;
};

void print_header() {
  std::printf("%8s %10s %10s %10s %10s %10s %10s %12s %12s\n", "fraction", "E- [GPa]", "E+ [GPa]", "K- [GPa]",
              "K+ [GPa]", "G- [GPa]", "G+ [GPa]", "alpha- [/K]", "alpha+ [/K]");
}

void print_row(const dem::IsotropicPhase& m, const dem::IsotropicPhase& p, double f) {
  const dem::HashinShtrikman hs = dem::hashin_shtrikman(m, p, f);
  std::printf("%8.3f %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %12.4e %12.4e\n", f, hs.E_lower_Pa * 1e-9,
              hs.E_upper_Pa * 1e-9, hs.K_lower_Pa * 1e-9, hs.K_upper_Pa * 1e-9, hs.G_lower_Pa * 1e-9,
              hs.G_upper_Pa * 1e-9, hs.alpha_lower_per_K, hs.alpha_upper_per_K);
}

void print_selsing(const BoundsArgs& a) {
  const dem::SelsingStresses s = dem::selsing_stresses(a.matrix, a.inclusion, a.delta_T_K);
  std::printf("Selsing (eq. 2-3): p = %.4f MPa/K; cooling by %g K: p = %.2f MPa, sigma_rad = %.2f MPa, "
              "sigma_orth = %.2f MPa\n",
              dem::selsing_pressure(a.matrix, a.inclusion, 1.0) * 1e-6, a.delta_T_K, s.p_Pa * 1e-6,
              s.sigma_rad_Pa * 1e-6, s.sigma_orth_Pa * 1e-6);
}

}  // namespace

void add_bounds_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "bounds", "Hashin-Shtrikman bounds and Selsing's pressure of a two-phase material (default: Table 1)");
  auto a = std::make_shared<BoundsArgs>();
  auto fraction = std::make_shared<double>(0.0);
  auto* fopt = cmd->add_option("--fraction", *fraction, "inclusion volume fraction in [0, 1]; without it, a table "
                                                        "over 0, 0.05, ..., 0.45")
                   ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--json", a->json, "print JSON (one object with --fraction, else an array)");
  cmd->add_option("--matrix-E", a->matrix.E_Pa, "matrix Young's modulus [Pa]")->capture_default_str();
  cmd->add_option("--matrix-nu", a->matrix.nu, "matrix Poisson's ratio, in (-1, 0.5)")->capture_default_str();
  cmd->add_option("--matrix-alpha", a->matrix.alpha_per_K, "matrix CTE [1/K]")->capture_default_str();
  cmd->add_option("--inclusion-E", a->inclusion.E_Pa, "inclusion Young's modulus [Pa]")->capture_default_str();
  cmd->add_option("--inclusion-nu", a->inclusion.nu, "inclusion Poisson's ratio, in (-1, 0.5)")
      ->capture_default_str();
  cmd->add_option("--inclusion-alpha", a->inclusion.alpha_per_K, "inclusion CTE [1/K]")->capture_default_str();
  cmd->add_option("--delta-T", a->delta_T_K, "cooling magnitude T_initial - T_final [K] for Selsing's pressure")
      ->capture_default_str();
  cmd->callback([&exit_code, a, fraction, fopt] {
    exit_code = guarded([&] {
      check_bounds_inputs(a->matrix, a->inclusion, a->delta_T_K, Spelling::cli);
      if (fopt->count() > 0) a->fraction = *fraction;
      if (a->fraction) {
        if (a->json) {
          std::cout << bounds_row(a->matrix, a->inclusion, *a->fraction, a->delta_T_K).dump(2) << "\n";
        } else {
          print_header();
          print_row(a->matrix, a->inclusion, *a->fraction);
          print_selsing(*a);
        }
        return;
      }
      nlohmann::json rows = nlohmann::json::array();
      if (!a->json) print_header();
      for (int i = 0; i < kBoundsTableRows; ++i) {
        const double f = kBoundsTableStep * i;
        if (a->json)
          rows.push_back(bounds_row(a->matrix, a->inclusion, f, a->delta_T_K));
        else
          print_row(a->matrix, a->inclusion, f);
      }
      if (a->json)
        std::cout << rows.dump(2) << "\n";
      else
        print_selsing(*a);
    });
  });
}

}  // namespace thermodem
