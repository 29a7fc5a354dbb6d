# A tiny two-phase sample for the fuzz targets (tests/fuzz): the resources of the FMU
# targets' instances, and the run, pack and cosim that write the binary seeds (a sample file,
# checkpoints, state buffers, FMU states) at test time. The default's materials and element
# size, 64 elements, inclusions of 80 um; a 10 K cooling in two master steps.
name: fuzz_tiny
seed: 3
sample:
  build: {elements: 64, box_side_m: 4.085e-4}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 80.0e-6, radius_spread: 0.10}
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
