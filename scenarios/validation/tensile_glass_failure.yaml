# sigma_M_f of the calibrated glass (scenarios/materials/glass.yaml): the destructive tensile
# test `thermodem calibrate` runs (faces at 1e-10 m per iteration, local damping 0.3, to
# failure), on one 10,000-element sample of the 2.2 mm cube, seed 1. With the paper's rule
# (`failure.rule: paper`, the default) it checks the calibration's sigma_M_f = 50 MPa; with
# `--set failure.rule=softening` it measures what the softening law (docs/softening.md) does to
# the strength at the same sigma_f_mu.
name: tensile_glass_failure
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
integrator: {local_damping: 0.3}
temperature: {initial_K: 293.15}
stages:
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02, stop_at_failure: true}
output: {every_iterations: 100}
