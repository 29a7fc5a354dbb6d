# A mesh-objectivity test without heat (docs/notched-bar.md): a glass sample with a straight
# single-edge notch, pulled along x to failure. The notch is the half-plane x = 1.1 mm reaching
# 0.44 mm (a/W = 0.2) into the sample from the face y-, its bonds removed before loading; the
# faces S_x- and S_x+ move apart at 1e-10 m per iteration each, the rate of the calibration's
# destructive tests (scenarios/materials/glass.yaml). The builder packs cubes only, so the
# "bar" is the 2.2 mm cube: W = B = 2.2 mm, 2.2 mm between the loaded faces.
# The tensile stage's peak is the result: sigma_f_M_Pa (the nominal stress) and peak_force_N,
# against the LEFM load K_Ic W B / (sqrt(pi a) F(a/W)) of single-edge-notched tension.
# Resolutions: --set sample.build.elements=N; another failure rule: --set failure.rule=NAME.
name: notched_bar
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  notch: {normal: x, position_m: 1.1e-3, face: y_minus, depth_m: 0.44e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
integrator: {local_damping: 0.3}
stages:
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 2.0e-3}
output: {every_iterations: 100}
