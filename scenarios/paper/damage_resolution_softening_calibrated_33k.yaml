# The damaged resolution study of the softening rule at per-resolution calibrated materials,
# 33,000 elements: 30 % and 45 % inclusions, the series interface rule, seeds 1
# and 2, failure.rule softening with the glass calibrated under that rule on 33,000-element samples
# (glass_softening_33k.yaml: sigma_f_mu 27.857 MPa for sigma_M_f = 50 MPa; its elastic set for E_M = 72 GPa,
# nu_M = 0.23). damage_resolution_softening_33k.yaml is the same study at one sigma_f_mu (31.06 MPa)
# and the 10,000-element elastic set at every resolution.
# The rates: 1/4 of resolution_33k.yaml's rates (0.0335 K and 1.34e-11 m per iteration), as damage_resolution_softening_33k.yaml: converged from 1/4 on at 33,000 elements.
#   build/bin/thermodem sweep scenarios/paper/damage_resolution_softening_calibrated_33k.yaml --out out/paper/damage_resolution_softening_calibrated_33k --jobs 2
scenario: two_phase.yaml
set:
  sample.build.elements: 33000
  materials.interface_bonds: series
  materials.matrix.file: ../materials/glass_softening_33k.yaml
  failure.rule: softening
  stages[0].dilatometry.dT_per_iteration_K: 0.008375
  stages[0].dilatometry.relax_iterations: 2980
  stages[1].tensile.displacement_per_iteration_m: 0.335e-11
vary:
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
