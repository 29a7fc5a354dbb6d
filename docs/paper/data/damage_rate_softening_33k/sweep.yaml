# the sweep file /work/main/scenarios/paper/damage_rate_softening_33k.yaml as last run into this folder
# damage_rate_softening_10k.yaml at 33,000 elements (the sample of resolution_33k.yaml, whose
# rates are 10,000's divided by (33,000 / 10,000)^(1/3) = 1.49, the ratio of the time steps):
# 30 % inclusions, the series interface rule, seed 1, failure.rule softening with the glass's
# sigma_f_mu of 10,000 elements (31.06 MPa), as the resolution sweeps keep 10,000's calibration.
# The cooling and the tensile loading together at 1/8, 1/4, 1/2 and 1 times resolution_33k.yaml's
# rates, the slowest first (so that two jobs share the iterations about equally: the 1/8 run on
# one, the others after each other on the second; each run is a point of the table on its own):
#   stages=v1  0.0041875 K and 0.1675e-11 m per iteration  (1/8)
#   stages=v2  0.008375  K and 0.335e-11  m                (1/4)
#   stages=v3  0.01675   K and 0.67e-11   m                (1/2)
#   stages=v4  0.0335    K and 1.34e-11   m                (1: the resolution study's rates)
# The final relaxation keeps resolution_33k.yaml's 2,980 iterations.
#   build/bin/thermodem sweep scenarios/paper/damage_rate_softening_33k.yaml --out out/paper/damage_rate_softening_33k --jobs 2
# Recorded in docs/paper/data/damage_rate_softening_33k; tools/rate_table.py prints the table,
# docs/paper-reproduction.md "The softening rule against the rate" reads it.
scenario: two_phase.yaml
set:
  sample.build.elements: 33000
  sample.inclusions.volume_fraction: 0.30
  materials.interface_bonds: series
  materials.matrix.sigma_f_mu_Pa: 31.06e6
  failure.rule: softening
  seed: 1
vary:
  stages:
    - - dilatometry:
          delta_T_K: -430
          dT_per_iteration_K: 0.0041875
          relax_iterations: 2980
          fits: &fits
            - {key: alpha_M_fit_per_K, from_K: 723.15, to_K: 293.15}
            - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
            - {key: alpha_M_damaged_per_K, from_K: 573.15, to_K: 293.15}
      - tensile: {displacement_per_iteration_m: 0.1675e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.008375, relax_iterations: 2980, fits: *fits}
      - tensile: {displacement_per_iteration_m: 0.335e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.01675, relax_iterations: 2980, fits: *fits}
      - tensile: {displacement_per_iteration_m: 0.67e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.0335, relax_iterations: 2980, fits: *fits}
      - tensile: {displacement_per_iteration_m: 1.34e-11, max_strain: 1.0e-4, frozen: true}
