#include "driver/bounds_table.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace thermodem {

namespace {

void check_phase(const std::string& prefix, const dem::IsotropicPhase& ph) {
  if (!(std::isfinite(ph.E_Pa) && ph.E_Pa > 0.0))
    throw std::invalid_argument(prefix + "E must be a positive Young's modulus [Pa], got " + std::to_string(ph.E_Pa));
  if (!(ph.nu > -1.0 && ph.nu < 0.5))
    throw std::invalid_argument(prefix + "nu must lie in (-1, 0.5), got " + std::to_string(ph.nu));
  if (!std::isfinite(ph.alpha_per_K)) throw std::invalid_argument(prefix + "alpha must be finite");
}

}  // namespace

void check_bounds_inputs(const dem::IsotropicPhase& matrix, const dem::IsotropicPhase& inclusion, double delta_T_K,
                         Spelling spelling) {
  const bool cli = spelling == Spelling::cli;
  check_phase(cli ? "--matrix-" : "matrix_", matrix);
  check_phase(cli ? "--inclusion-" : "inclusion_", inclusion);
  if (!std::isfinite(delta_T_K)) throw std::invalid_argument(std::string(cli ? "--delta-T" : "delta_T") + " must be finite");
}

nlohmann::json bounds_row(const dem::IsotropicPhase& matrix, const dem::IsotropicPhase& inclusion, double f,
                          double delta_T_K) {
  const dem::HashinShtrikman hs = dem::hashin_shtrikman(matrix, inclusion, f);
  return {{"fraction", f},
          {"K_lower_Pa", hs.K_lower_Pa},
          {"K_upper_Pa", hs.K_upper_Pa},
          {"G_lower_Pa", hs.G_lower_Pa},
          {"G_upper_Pa", hs.G_upper_Pa},
          {"E_lower_Pa", hs.E_lower_Pa},
          {"E_upper_Pa", hs.E_upper_Pa},
          {"alpha_lower_per_K", hs.alpha_lower_per_K},
          {"alpha_upper_per_K", hs.alpha_upper_per_K},
          {"selsing_pressure_per_K_Pa", dem::selsing_pressure(matrix, inclusion, 1.0)},
          {"delta_T_K", delta_T_K},
          {"selsing_pressure_Pa", dem::selsing_pressure(matrix, inclusion, delta_T_K)}};
}

}  // namespace thermodem
