name: fixture_tiny
seed: 2
sample:
  build: {elements: 40, box_side_m: 3.0e-4}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 60.0e-6, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule: {points: [[0, 723.15], [86, 643.15]], master_step_s: 43, max_dT_per_iteration_K: 2,
               relaxation: none}
output: {every_iterations: 100}
