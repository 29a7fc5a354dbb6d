// Parameters of the virtual tests a scenario chains (paper section 4.6.1 and 5.1).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dem {

// A linear regression of the thermal strain against temperature over [from_K, to_K] (in
// either order), reported under `key` in the summary (section 7: damaged and undamaged CTE).
struct AlphaFit {
  std::string key;
  double from_K = 0;
  double to_K = 0;
};

// Virtual dilatometry (eq. 21-23), or a cooling: ramp T by delta_T_K at dT_per_iteration_K,
// then relax; optional regressions of the strain-temperature curve.
struct DilatometryStage {
  double delta_T_K = 500;
  double dT_per_iteration_K = 0.05;
  std::size_t relax_iterations = 0;
  std::vector<AlphaFit> fits;
};

// Virtual tensile test (eq. 25-33): opposite imposed x-displacements of S_x+ and S_x-.
struct TensileStage {
  double displacement_per_iteration_m = 2e-11;  // imposed on each face, in opposite senses
  double max_strain = 2e-4;                     // stop when eps_xx reaches this
  std::size_t hold_iterations = 0;              // optional hold at max strain
  bool frozen = false;         // no bond breaks during the test (non-destructive, sigma_f = inf)
  double failure_drop = 0.2;   // failure: sigma_xx falls below (1 - failure_drop) of its peak
  bool stop_at_failure = true; // end the loading once failure is detected
};

// Free relaxation at constant temperature.
struct RelaxStage {
  std::size_t iterations = 1000;
};

}  // namespace dem
