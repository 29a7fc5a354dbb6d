# Lumped cooling (Biot << 0.1): a 1 mm alumina cube (k 30 W/(m K)), bonded and started at
# 393.15 K, cooled on all six faces by h = 50 W/(m^2 K) towards T_inf = 293.15 K for two time
# constants tau = rho c_p L^3 / (h 6 L^2) = 11.65 s; Biot h (L/2) / k = 8.3e-4. The mean
# temperature follows T_inf + (T0 - T_inf) exp(-t / tau): docs/thermal.md, "Thermal stages".
# Backward Euler at tau / 400; a conduction check, the mechanics does not move (iterations_per_step 0).
name: cooling_lumped
seed: 11
sample:
  build: {elements: 1500, box_side_m: 1.0e-3, solid_fraction: 0.58}
materials:
  matrix: {file: ../materials/alumina.yaml}
temperature: {initial_K: 393.15}
stages:
  - thermal:
      duration_s: 23.3
      time_step_s: 0.0291
      iterations_per_step: 0
      frozen: true
      faces:
        all: {condition: convection, h_W_per_m2_K: 50, T_inf_K: 293.15}
output: {every_iterations: 1000}
