# The damaged resolution study of the softening rule at per-resolution calibrated materials,
# 10,000 elements: 30 % and 45 % inclusions, the series interface rule, seeds 1
# and 2, failure.rule softening with the glass calibrated under that rule on 10,000-element samples
# (glass_softening.yaml: sigma_f_mu 30.102 MPa for sigma_M_f = 50 MPa; its elastic set for E_M = 72 GPa,
# nu_M = 0.23). damage_resolution_softening_10k.yaml is the same study at one sigma_f_mu (31.06 MPa)
# and the 10,000-element elastic set at every resolution.
# The rates: 1/8 of two_phase.yaml's rates (0.05 K and 2e-11 m per iteration), as damage_resolution_softening_10k.yaml.
#   build/bin/thermodem sweep scenarios/paper/damage_resolution_softening_calibrated_10k.yaml --out out/paper/damage_resolution_softening_calibrated_10k --jobs 2
scenario: two_phase.yaml
set:
  sample.build.elements: 10000
  materials.interface_bonds: series
  materials.matrix.file: ../materials/glass_softening.yaml
  failure.rule: softening
  stages[0].dilatometry.dT_per_iteration_K: 0.00625
  stages[0].dilatometry.relax_iterations: 2000
  stages[1].tensile.displacement_per_iteration_m: 0.25e-11
vary:
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
