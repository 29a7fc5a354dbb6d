# the sweep file /work/wt/rate/scenarios/paper/damage_rate_softening_10k.yaml as last run into this folder
# The damaged state against the loading rate under the softening failure rule
# (docs/softening.md), 10,000 elements: damage_rate_10k.yaml's sample (30 % inclusions, the
# series interface rule, seed 1, cooled 450 -> 20 C and then the frozen tensile test) with
# `failure.rule: softening`, glass G_f = 7.8 J/m^2 and the glass's sigma_f_mu recalibrated for
# the softening rule at 10,000 elements (31.06 MPa -> sigma_M_f 50.30 MPa on
# scenarios/validation/tensile_glass_failure.yaml, seed 1; docs/softening.md). The cooling and the
# tensile rates together at 1/8, 1/4, 1/2 and 1 times resolution_10k.yaml's:
#   stages=v1  0.00625 K and 0.25e-11 m per iteration  (1/8)
#   stages=v2  0.0125  K and 0.5e-11  m                (1/4)
#   stages=v3  0.025   K and 1.0e-11  m                (1/2)
#   stages=v4  0.05    K and 2.0e-11  m                (1: the resolution study's rates)
#   nice -n 10 thermodem sweep scenarios/paper/damage_rate_softening_10k.yaml --out out/paper/damage_rate_softening_10k --jobs 2
# Recorded in docs/paper/data/damage_rate_softening_10k; tools/rate_table.py prints the table,
# docs/paper-reproduction.md "The damaged state against the loading rate" reads it.
scenario: two_phase.yaml
set:
  sample.inclusions.volume_fraction: 0.30
  materials.interface_bonds: series
  materials.matrix.sigma_f_mu_Pa: 31.06e6
  failure.rule: softening
  seed: 1
vary:
  stages:
    - - dilatometry:
          delta_T_K: -430
          dT_per_iteration_K: 0.00625
          relax_iterations: 2000
          fits: &fits
            - {key: alpha_M_fit_per_K, from_K: 723.15, to_K: 293.15}
            - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
            - {key: alpha_M_damaged_per_K, from_K: 573.15, to_K: 293.15}
      - tensile: {displacement_per_iteration_m: 0.25e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.0125, relax_iterations: 2000, fits: *fits}
      - tensile: {displacement_per_iteration_m: 0.5e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.025, relax_iterations: 2000, fits: *fits}
      - tensile: {displacement_per_iteration_m: 1.0e-11, max_strain: 1.0e-4, frozen: true}
    - - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.05, relax_iterations: 2000, fits: *fits}
      - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
