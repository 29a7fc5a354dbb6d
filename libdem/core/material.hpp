// Micro (element-scale) parameters of one material, as calibrated (paper Table 3).
#pragma once

#include <limits>
#include <string>

namespace dem {

struct Material {
  std::string name;
  double E_mu_Pa = 0;              // beam Young's modulus E_mu
  double R_mu = 0;                 // beam radius ratio: beam radius = R_mu * mean radius of its two elements
  double nu_mu = 0.3;              // beam Poisson ratio, sets G_mu = E_mu / (2 (1 + nu_mu))
  double alpha_mu_per_K = 0;       // linear thermal expansion of the beam free length
  double density_kg_per_m3 = 0;    // element density (mass = density * sphere volume)
  double sigma_f_mu_Pa = std::numeric_limits<double>::infinity();  // hydrostatic failure threshold
  double conductivity_W_per_m_K = 0;    // heat conductivity k (thermal/conduction.hpp); 0: not given
  double specific_heat_J_per_kg_K = 0;  // c_p: an element's heat capacity is density c_p Omega_i
  // Fracture energy G_f per crack area [J/m^2], which the softening failure rule dissipates
  // (failure/softening.hpp); 0: not given (the paper's rule does not use it).
  double fracture_energy_J_per_m2 = 0;

  double shear_modulus() const { return E_mu_Pa / (2.0 * (1.0 + nu_mu)); }
};

}  // namespace dem
