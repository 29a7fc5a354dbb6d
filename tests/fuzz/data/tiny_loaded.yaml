# tiny.yaml with its sample loaded from sample.h5 beside it (the FMU fuzz targets write that
# file at start-up from tiny.yaml, inclusions placed), so that an instance's initialization
# reads a file instead of packing one.
name: fuzz_tiny_loaded
seed: 3
sample:
  load: sample.h5
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule: {points: [[0, 723.15], [20, 713.15]], master_step_s: 10, max_dT_per_iteration_K: 0.5,
               relaxation: every_step, relax_max_iterations: 20}
output: {every_iterations: 10}
