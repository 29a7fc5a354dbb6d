# A thermal-cycle history: the bundled default's two-phase sample (2,000 elements,
# 30 % alumina in breakable glass) cooled 450 -> 20 C, heated back to 450 C and cooled again,
# through the Stepper: 50 s master steps of 5 K, ramped at 0.05 K per iteration, relaxed for at
# most 100 iterations. history.csv and the checkpoints record T, the strains and the broken
# bonds of every step. To branch one state into another history:
#   thermodem run scenarios/thermal_cycle.yaml --out out/cycle --checkpoint-at 4300,8600,12900
#   thermodem branch out/cycle/checkpoints/t4300.h5 scenarios/cycle_branch.csv --out out/branch
name: thermal_cycle
seed: 1
sample:
  build: {elements: 2000, box_side_m: 1.2866e-3}   # the element size of 10,000 in 2.2 mm
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: materials/glass.yaml}
  inclusion: {file: materials/alumina.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule:
      points: [[0, 723.15], [4300, 293.15], [8600, 723.15], [12900, 293.15]]
      master_step_s: 50
      relaxation: every_step
      relax_max_iterations: 100
output: {every_iterations: 500}
