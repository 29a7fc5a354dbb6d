# run elements=33000_interface_bonds=series of a thermodem sweep: the base scenario with sample.build.elements=33000, materials.interface_bonds=series
# with overrides applied
name: selsing
seed: 1
sample:
  build: {elements: 33000, box_side_m: 2.2e-3}
  inclusions: {centred_single: true, mean_radius_m: 250.0e-6}
materials:
  matrix: {file: ../../inputs/glass-775f0f9a00844fd9.yaml, sigma_f_mu_Pa: inf}
  inclusion: {file: ../../inputs/alumina-0a1bdb69b28ec902.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.05, relax_iterations: 6000}
output: {every_iterations: 200}
