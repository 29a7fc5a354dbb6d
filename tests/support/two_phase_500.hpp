// The 500-element two-phase sample of the CLI tests: 30 % alumina (unbreakable) in the calibrated
// glass (scenarios/materials/), the 0.81 mm cube, started at 723.15 K; as scenario text up to
// `stages:`, the stages for the caller to add.
#pragma once

#include <string>

namespace dem::testing {

inline std::string two_phase_500_scenario(const std::string& name) {
  return "name: " + name + R"(
sample:
  build: {elements: 500, box_side_m: 8.1e-4}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 200.0e-6}
materials:
  matrix: {file: )" THERMODEM_SOURCE_DIR R"(/scenarios/materials/glass.yaml}
  inclusion: {file: )" THERMODEM_SOURCE_DIR R"(/scenarios/materials/alumina.yaml, sigma_f_mu_Pa: inf}
temperature: {initial_K: 723.15}
stages:
)";
}

}  // namespace dem::testing
