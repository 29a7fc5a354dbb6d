# A water quench of the calibrated glass (scenarios/materials/glass.yaml), as in EN 820-3 and
# ASTM C1525: the 2.2 mm cube bonded and held at 293.15 K + dT (dT = 200 K here: above the
# critical dT of docs/thermal.md, "Thermal shock"), dropped into water at 293.15 K: every face
# cooled by h = 3e4 W/(m^2 K) (Biot h (L/2) / k = 33): the shock for 0.5 s in thermal steps of
# 5 ms, then the cool-down to within 1 % of dT of the water (1.5 s more, steps of 50 ms). Each
# thermal step (backward Euler) is followed by a static equilibrium of the mechanics and 20
# damped iterations, which check the failure criterion. Then the quenched sample's frozen
# tensile test, its retained E_M (stages[3]), then a tensile test to failure, its retained
# strength sigma_f_M (stages[4]; the faces at 1e-10 m per iteration, as `thermodem calibrate` pulls).
# `--set temperature.initial_K=...` chooses another dT; critical_dT.yaml sweeps it.
name: quench_glass
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
temperature: {initial_K: 493.15}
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
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02, stop_at_failure: true}
# stages[4] starts from stages[3]'s strain (1e-4, held), so its secant E_M and its nu_M are no
# material constants (and a cracked sample's nu_M is not the intact glass's): the guards on the
# secant against the fit and on nu_M against the calibration are off (stages[3] is elastic: its
# secant is its fit).
guards: {modulus_fit_mismatch: inf, nu_calibration_offset: inf}
output: {every_iterations: 1000}
