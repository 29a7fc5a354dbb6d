# Figure 10 of the paper: virtual tensile test of a ~10,000-element sample with the glass
# micro parameters of Table 3 (E_mu = 5,200 GPa, R_mu = 0.1). The faces S_x- and S_x+ move
# apart at 2e-11 m per iteration each (eps_xx rate 1.8e-8 per iteration: about 50 sound
# transits of the sample over the loading, quasi-static) up to eps_xx = 2e-4.
name: tensile_glass
seed: 1
sample:
  build:
    elements: 10000
    box_side_m: 2.2e-3
    radius_range: 0.25
    solid_fraction: 0.60
materials:
  matrix:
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
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 2.0e-4, hold_iterations: 0}
output:
  every_iterations: 50
