# A water quench of the two-phase sample of the paper's sections 6-7 (../paper/two_phase.yaml:
# 30 % alumina inclusions, mean radius 250 um +- 10 %, in the calibrated glass, series interface
# bonds, the alumina unbreakable), as in EN 820-3 and ASTM C1525: the 2.2 mm cube bonded and
# held at 293.15 K + dT (dT = 150 K here), dropped into water at 293.15 K: every face cooled by
# h = 3e4 W/(m^2 K) for 0.5 s in thermal steps of 5 ms, then the cool-down to within 0.5 K of
# the water (1.5 s more, steps of 50 ms). Each thermal step (backward Euler) is followed by a
# static equilibrium of the mechanics and 20 damped iterations, which check the failure
# criterion. Then the quenched sample's frozen tensile test: its retained E_M.
# The alumina conducts 30 times better than the glass (k 30 against 1 W/(m K)): the sample's
# effective conductivity is about 3 W/(m K) (docs/thermal.md, "Two phases"), its Biot number
# h (L/2) / k_eff about 11. The sample is bonded hot, so its cooling also brings back the
# phases' mismatch (alpha 11.6e-6 against 7.6e-6 /K): docs/thermal.md, "Thermal shock", says
# which bonds the quench breaks and which the same cooling done slowly does.
# `--set temperature.initial_K=...` chooses another dT.
name: quench_two_phase
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
reference:   # paper Table 1
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
temperature: {initial_K: 443.15}
stages:
  - thermal:
      duration_s: 0.5
      time_step_s: 5.0e-3
      mechanics: static
      iterations_per_step: 20
      faces:
        all: {condition: convection, h_W_per_m2_K: 3.0e4, T_inf_K: 293.15}
  - thermal:
      duration_s: 1.5
      time_step_s: 5.0e-2
      mechanics: static
      iterations_per_step: 20
      faces:
        all: {condition: convection, h_W_per_m2_K: 3.0e4, T_inf_K: 293.15}
  - relax: {iterations: 2000}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 1000}
