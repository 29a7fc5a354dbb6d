# The FMU's bundled scenario (resources/scenario.yaml): the bundled default of
# scenarios/default.yaml (30 % alumina inclusions in glass, 723.15 K at the start) on the
# prebuilt 2,000-element sample resources/sample.h5 (written at build time by
# `thermodem pack --elements 2000 --side 1.2866e-3 --seed 1`, the default's packing), so
# instantiating the FMU does not pack. The FMU reads the sample, materials, integrator and
# initial temperature; its own parameters set the stepper (max_dT_per_iteration, ...), and the
# master's input T drives the temperature. The stage below makes the file a complete scenario
# (`thermodem run resources/scenario.yaml` runs the same cooling the default experiment drives).
name: fmu_default
seed: 1
sample:
  load: sample.h5
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
  interface_bonds: series   # a glass and an alumina half-beam in series (docs/runs.md, "Interface bonds")
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule: {points: [[0, 723.15], [8600, 293.15]], master_step_s: 100}
output: {every_iterations: 100}
