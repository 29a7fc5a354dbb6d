# The damaged resolution study of the softening rule, 33000 elements: 30 % and 45 %
# inclusions, the series interface rule, seeds 1 and 2, failure.rule softening with the glass's
# 10,000-element sigma_f_mu under that rule (31.06 MPa, docs/softening.md), kept at every
# resolution as the resolution sweeps keep 10,000's calibration. The rates: 1/4 of resolution_33k.yaml's rates (0.0335 K and 1.34e-11 m per iteration): at 33,000 elements the rate series (damage_rate_softening_33k) is converged from 1/4 on (1/4 and 1/8 agree to 0.2 % on E_M, 0.07 % on alpha_M, 0.2 % on S_c).
#   build/bin/thermodem sweep scenarios/paper/damage_resolution_softening_33k.yaml --out out/paper/damage_resolution_softening_33k --jobs 2
# The three files (10k, 33k, 100k) together: tools/rate_table.py prints each folder's table.
scenario: two_phase.yaml
set:
  sample.build.elements: 33000
  materials.interface_bonds: series
  materials.matrix.sigma_f_mu_Pa: 31.06e6
  failure.rule: softening
  stages[0].dilatometry.dT_per_iteration_K: 0.008375
  stages[0].dilatometry.relax_iterations: 2980
  stages[1].tensile.displacement_per_iteration_m: 0.335e-11
vary:
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1, 2]
