// Parameters of the virtual tests a scenario chains (paper section 4.6.1 and 5.1).
#pragma once

#include <cstddef>

namespace dem {

// Virtual dilatometry (eq. 21-23): ramp T by delta_T_K at dT_per_iteration_K, then relax.
struct DilatometryStage {
  double delta_T_K = 500;
  double dT_per_iteration_K = 0.05;
  std::size_t relax_iterations = 0;
};

// Virtual tensile test (eq. 25-33): opposite imposed x-displacements of S_x+ and S_x-.
struct TensileStage {
  double displacement_per_iteration_m = 2e-11;  // imposed on each face, in opposite senses
  double max_strain = 2e-4;                     // stop when eps_xx reaches this
  std::size_t hold_iterations = 0;              // optional hold at max strain
};

// Free relaxation at constant temperature.
struct RelaxStage {
  std::size_t iterations = 1000;
};

}  // namespace dem
