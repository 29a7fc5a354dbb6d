// The rows of `thermodem bounds --json` (Hashin–Shtrikman, Levin, Selsing), shared by the
// command and the Python module's thermodem.bounds().
#pragma once

#include "thermodem/analysis/bounds.hpp"

#include <nlohmann/json.hpp>

namespace thermodem {

// How the caller names its inputs in messages: `--matrix-E`, `--delta-T` on the command line,
// `matrix_E`, `delta_T` in Python.
enum class Spelling { cli, python };

// Throws std::invalid_argument naming the input for a non-positive or non-finite E, a nu
// outside (-1, 0.5), a non-finite alpha or a non-finite cooling delta_T_K.
void check_bounds_inputs(const dem::IsotropicPhase& matrix, const dem::IsotropicPhase& inclusion, double delta_T_K,
                         Spelling spelling);

// One row for inclusion volume fraction f in [0, 1]: K, G, E bounds [Pa], alpha bounds [1/K],
// Selsing's pressure per kelvin of cooling and for a cooling by delta_T_K [Pa].
nlohmann::json bounds_row(const dem::IsotropicPhase& matrix, const dem::IsotropicPhase& inclusion, double f,
                          double delta_T_K);

// Without a fraction: the table over 0, 0.05, ..., 0.45.
inline constexpr int kBoundsTableRows = 10;
inline constexpr double kBoundsTableStep = 0.05;
// The default cooling for Selsing's pressure: 450 -> 20 °C [K].
inline constexpr double kBoundsDefaultDeltaT_K = 430.0;

}  // namespace thermodem
