# The resolution study of the interface rule, 100,000 elements (about 500 per inclusion at 30 %), same cube
# and study as resolution_10k.yaml, two samples each (16 runs, about 12 CPU-minutes each).
# Rates per iteration divided by (100,000 / 10,000)^(1/3) = 2.154 (see resolution_33k.yaml):
# 0.0232 K and 0.93e-11 m per iteration, 4,310 relaxation iterations. Halved-rate check:
#   thermodem sweep scenarios/paper/resolution_100k.yaml --out out/paper/res100k_half --jobs 2 \
#     --set seed=1 --set 'stages[0].dilatometry.dT_per_iteration_K=0.0116' \
#     --set 'stages[1].tensile.displacement_per_iteration_m=0.465e-11'
scenario: two_phase.yaml
set:
  sample.build.elements: 100000
  stages[0].dilatometry.dT_per_iteration_K: 0.0232
  stages[0].dilatometry.relax_iterations: 4310
  stages[1].tensile.displacement_per_iteration_m: 0.93e-11
vary:
  materials.interface_bonds: [series, matrix]
  materials.matrix.sigma_f_mu_Pa: [inf, ~]
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
