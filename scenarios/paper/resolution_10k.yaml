# The resolution study of the interface rule, 10,000 elements (about 50 per inclusion at 30 %): 30 % and 45 %
# inclusions, undamaged (glass unbreakable, sigma inf) and damaged (the calibrated glass, ~),
# with both interface rules (series: glass and alumina half-beams in series; matrix: the
# paper's all-glass interface bond), four samples each: 32 runs of two_phase.yaml.
# resolution_33k.yaml and resolution_100k.yaml are the same study on finer samples in the same
# 2.2 mm cube; selsing_resolution.yaml the single inclusion. Quasi-static check: the same
# sweep with both rates halved (cooling 0.025 K and tensile 1.0e-11 m per iteration):
#   thermodem sweep scenarios/paper/resolution_10k.yaml --out out/paper/res10k --jobs 2
#   thermodem sweep scenarios/paper/resolution_10k.yaml --out out/paper/res10k_half --jobs 2 \
#     --set seed=1 --set 'stages[0].dilatometry.dT_per_iteration_K=0.025' \
#     --set 'stages[1].tensile.displacement_per_iteration_m=1.0e-11'
# tools/plot_paper.py draws the resolution figure from the three tables.
scenario: two_phase.yaml
vary:
  materials.interface_bonds: [series, matrix]
  materials.matrix.sigma_f_mu_Pa: [inf, ~]
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2, 3, 4]
