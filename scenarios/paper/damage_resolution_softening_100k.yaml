# The damaged resolution study of the softening rule, 100000 elements: 30 % and 45 %
# inclusions, the series interface rule, seeds 1 and 2, failure.rule softening with the glass's
# 10,000-element sigma_f_mu under that rule (31.06 MPa, docs/softening.md), kept at every
# resolution as the resolution sweeps keep 10,000's calibration. The rates: 1/4 of resolution_100k.yaml's rates (0.0232 K and 0.93e-11 m per iteration), the rate converged at 33,000 elements in rates scaled by the time step (not measured at 100,000).
#   build/bin/thermodem sweep scenarios/paper/damage_resolution_softening_100k.yaml --out out/paper/damage_resolution_softening_100k --jobs 2
# The three files (10k, 33k, 100k) together: tools/rate_table.py prints each folder's table.
scenario: two_phase.yaml
set:
  sample.build.elements: 100000
  materials.interface_bonds: series
  materials.matrix.sigma_f_mu_Pa: 31.06e6
  failure.rule: softening
  stages[0].dilatometry.dT_per_iteration_K: 0.0058
  stages[0].dilatometry.relax_iterations: 4310
  stages[1].tensile.displacement_per_iteration_m: 0.2325e-11
vary:
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
