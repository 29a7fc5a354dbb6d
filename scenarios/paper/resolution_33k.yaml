# The resolution study of the interface rule, 33,000 elements (about 165 per inclusion at 30 %, the paper's
# ~200), same cube and study as resolution_10k.yaml, two samples each (16 runs). A finer
# sample has smaller elements and a time step smaller by (33,000 / 10,000)^(1/3) = 1.49, so
# the rates per iteration are divided by 1.49 to keep the cooling and the tensile test as
# slow in physical time as at 10,000 elements (and the final relaxation as long):
# 0.0335 K and 1.34e-11 m per iteration, 2,980 relaxation iterations. Halved-rate check:
#   thermodem sweep scenarios/paper/resolution_33k.yaml --out out/paper/res33k_half --jobs 2 \
#     --set seed=1 --set 'stages[0].dilatometry.dT_per_iteration_K=0.01675' \
#     --set 'stages[1].tensile.displacement_per_iteration_m=0.67e-11'
scenario: two_phase.yaml
set:
  sample.build.elements: 33000
  stages[0].dilatometry.dT_per_iteration_K: 0.0335
  stages[0].dilatometry.relax_iterations: 2980
  stages[1].tensile.displacement_per_iteration_m: 1.34e-11
vary:
  materials.interface_bonds: [series, matrix]
  materials.matrix.sigma_f_mu_Pa: [inf, ~]
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
