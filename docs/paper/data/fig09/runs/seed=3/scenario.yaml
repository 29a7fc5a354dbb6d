# run seed=3 of a thermodem sweep: the base scenario with seed=3
# with overrides applied
name: free_expansion
seed: 3
sample:
  build:
    elements: 10000
    box_side_m: 2.2e-3
    radius_range: 0.25
    solid_fraction: 0.60
materials:
  matrix:
    name: glass_alpha_7.6
    E_mu_Pa: 5.2e12
    R_mu: 0.1
    nu_mu: 0.3
    alpha_mu_per_K: 7.6e-6
    density_kg_per_m3: 2570
integrator:
  scheme: velocity_verlet
  local_damping: 0.3
temperature:
  initial_K: 293.15
stages:
  - dilatometry: {delta_T_K: 500, dT_per_iteration_K: 0.05, relax_iterations: 15000}
output:
  every_iterations: 100
