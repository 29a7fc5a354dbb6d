# The damaged state against the loading rate, 10,000 elements (the sample of
# resolution_10k.yaml): 30 % inclusions, the calibrated (breakable) glass, both interface rules,
# cooled 450 -> 20 C and then the frozen tensile test of two_phase.yaml, with the cooling and
# the tensile loading both at 1/8, 1/4, 1/2 and 1 times resolution_10k.yaml's rates:
#   stages=v1  0.00625 K and 0.25e-11 m per iteration  (1/8)
#   stages=v2  0.0125  K and 0.5e-11  m                (1/4)
#   stages=v3  0.025   K and 1.0e-11  m                (1/2)
#   stages=v4  0.05    K and 2.0e-11  m                (1: the resolution study's rates)
# The final relaxation keeps its 2,000 iterations. The two rates change together, so the
# whole `stages` list is the varied value (a sweep varies each key on its own). The seed
# varies slowest, so each seed's rates are all done before the next seed starts, the slowest
# rate first.
#   nice -n 10 thermodem sweep scenarios/paper/damage_rate_10k.yaml --out out/paper/damage_rate_10k --jobs 1
# Recorded in docs/paper/data/damage_rate_10k; docs/paper-reproduction.md "The damaged state
# against the loading rate" reads it.
scenario: two_phase.yaml
set:
  sample.inclusions.volume_fraction: 0.30
vary:
  seed: [1, 2]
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
  materials.interface_bonds: [series, matrix]
