# The calibrated glass (scenarios/materials/glass.yaml) pulled to failure: sigma_M_f as
# `thermodem calibrate` measures it (faces at 1e-10 m per iteration, local damping 0.3), on one
# 10,000-element sample, seed 1 (the calibration table gives 50.54 MPa for it under the paper's rule);
# `--set failure.rule=nonlocal --set failure.nonlocal_radius_m=2.5e-4` measures the nonlocal
# rule's (docs/nonlocal-failure.md).
name: tensile_glass_strength
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
integrator: {local_damping: 0.3}
stages:
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02, stop_at_failure: true}
output: {every_iterations: 200}
