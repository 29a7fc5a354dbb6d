# A small two-phase sample for the FMI tests (fast: 300 elements, packed at instantiation):
# the default's materials and element size, 30 % inclusions of 150 um. The schedule stage is
# the cooling 450 -> 20 C that tests/fmi compares between `thermodem run` and the FMU.
name: fmi_small
seed: 1
sample:
  build: {elements: 300, box_side_m: 6.836e-4}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 150.0e-6, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule: {points: [[0, 723.15], [430, 293.15]], master_step_s: 43, max_dT_per_iteration_K: 0.5,
               relaxation: every_step, relax_max_iterations: 200}
output: {every_iterations: 100}
# Its fast ramp (0.5 K per iteration) cracks the sample with K/U far above the cracking guard's
# threshold (0.3-0.8 against 2e-3): off here, so the tests' steps answer OK; the guard's own
# test (test_fmi_guards.cpp, cracking_guard) sets it.
guards: {cracking_kinetic_ratio: inf}
