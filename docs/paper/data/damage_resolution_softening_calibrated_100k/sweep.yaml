# the sweep file /work/main/scenarios/paper/damage_resolution_softening_calibrated_100k.yaml as last run into this folder
# The damaged resolution study of the softening rule at per-resolution calibrated materials,
# 100,000 elements: 30 % and 45 % inclusions, the series interface rule, seeds 1
# and 2, failure.rule softening with the glass calibrated under that rule on 100,000-element samples
# (glass_softening_100k.yaml: sigma_f_mu 25.800 MPa for sigma_M_f = 50 MPa; its elastic set for E_M = 72 GPa,
# nu_M = 0.23). damage_resolution_softening_100k.yaml is the same study at one sigma_f_mu (31.06 MPa)
# and the 10,000-element elastic set at every resolution.
# The rates: 1/4 of resolution_100k.yaml's rates (0.0232 K and 0.93e-11 m per iteration), as
# damage_resolution_softening_100k.yaml: the rate converged at 33,000 elements, in rates scaled by the time step.
#   build/bin/thermodem sweep scenarios/paper/damage_resolution_softening_calibrated_100k.yaml --out out/paper/damage_resolution_softening_calibrated_100k --jobs 2
scenario: two_phase.yaml
set:
  sample.build.elements: 100000
  materials.interface_bonds: series
  materials.matrix.file: ../materials/glass_softening_100k.yaml
  failure.rule: softening
  stages[0].dilatometry.dT_per_iteration_K: 0.0058
  stages[0].dilatometry.relax_iterations: 4310
  stages[1].tensile.displacement_per_iteration_m: 0.2325e-11
vary:
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
