# The glass tensile tests of the paper's section 5.3 (Figures 10-11), the base of
# fig10_11_calibration.yaml, with the calibrated glass of scenarios/materials/glass.yaml in
# the 2.2 mm cube, measured as `thermodem calibrate` measures it: a frozen tensile test to
# eps_xx = 1e-4 (faces at 2e-11 m per iteration) for E_M and nu_M (stages.0.E_M_Pa,
# stages.0.nu_M), the sample released and relaxed, then a destructive one (faces at 1e-10 m
# per iteration, up to the stress drop) for sigma_M_f (sigma_f_M_Pa). summary.json's
# top-level E_M_Pa and nu_M are those of the last tensile test, the destructive one, at its
# peak; read the elastic ones from stage 0.
name: paper_tensile_glass
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
integrator: {local_damping: 0.3}
temperature: {initial_K: 293.15}
stages:
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
  - relax: {iterations: 2000}
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02}
output: {every_iterations: 50}
