# The slab of docs/thermal.md through `thermodem run`: a 1 mm glass cube at 293.15 K whose face
# x_minus is held at 393.15 K from t = 0, the other faces adiabatic, for a t / L^2 = 0.5
# (a = k / (rho c_p) = 4.63e-7 m^2/s, L^2 / a = 2.16 s). Backward Euler in steps of L^2 / a / 400.
# A conduction check: the mechanics does not move (iterations_per_step 0), and the stage is
# frozen (the 100 K gradient would crack the glass).
# The time series' T_mean against the semi-infinite slab's T0 + 2 dT sqrt(a t / pi) / L at
# early times (docs/thermal.md, "Thermal stages").
name: conduction_slab
seed: 11
sample:
  build: {elements: 4000, box_side_m: 1.0e-3, solid_fraction: 0.58}
materials:
  matrix: {file: ../materials/glass.yaml}
temperature: {initial_K: 293.15}
stages:
  - thermal:
      duration_s: 1.08
      time_step_s: 5.4e-3
      frozen: true
      iterations_per_step: 0
      faces:
        x_minus: {condition: temperature, T_K: 393.15}
output: {every_iterations: 1000}
