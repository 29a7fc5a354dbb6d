# The bundled default (`thermodem run` with no argument): a small glass sample heated by
# 100 K (virtual dilatometry), then pulled along x (virtual tensile test).
name: default
seed: 1
sample:
  build:
    elements: 2000
    box_side_m: 1.2866e-3     # same element size as 10,000 elements in 2.2 mm
    radius_range: 0.25
    solid_fraction: 0.60
materials:
  matrix:                     # glass, paper Table 3 micro parameters
    name: glass
    E_mu_Pa: 5.2e12
    R_mu: 0.1
    nu_mu: 0.3
    alpha_mu_per_K: 11.6e-6
    density_kg_per_m3: 2570
integrator:
  scheme: velocity_verlet
  local_damping: 0.3
temperature:
  initial_K: 293.15
stages:
  - dilatometry: {delta_T_K: 100, dT_per_iteration_K: 0.05, relax_iterations: 2000}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, hold_iterations: 0}
output:
  every_iterations: 50
