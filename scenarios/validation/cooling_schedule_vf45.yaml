# The damaged two-phase cooling of damaged_vf45.yaml (45 % alumina in breakable glass,
# 10,000 elements, 450 -> 20 C) driven through the Stepper as a master would drive the FMU:
# a piecewise-linear schedule of 4300 s cut into 50 s master steps (5 K each, ramped at
# 0.05 K per iteration, then relaxed for at most 100 iterations). This is the run the
# checkpoint/restart figures of docs/runs.md are measured on: run it with --checkpoint-every,
# resume from a middle checkpoint, compare the two final.h5 with h5diff --exclude-path /meta.
name: cooling_schedule_vf45
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.45, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule:
      points: [[0, 723.15], [4300, 293.15]]
      master_step_s: 50
      max_dT_per_iteration_K: 0.05
      relaxation: every_step
      relax_max_iterations: 100
output: {every_iterations: 200}
