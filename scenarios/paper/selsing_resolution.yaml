# The resolution study of the interface rule, the single inclusion (paper eq. 2-3): Selsing's pressure
# against the mean hydrostatic stress of the inclusion's elements (results.csv:
# inclusion_hydrostatic_stress_Pa, inclusion_core_hydrostatic_stress_Pa against
# selsing_pressure_Pa) at 10,000, 33,000 and 100,000 elements, both interface rules. The
# stress is read after 6,000 relaxation iterations (the residual force ratio is in
# summary.json), so the cooling's rate per iteration is kept at 0.05 K at every resolution.
#   thermodem sweep scenarios/paper/selsing_resolution.yaml --out out/paper/selsing --jobs 2
scenario: ../validation/selsing.yaml
vary:
  sample.build.elements: [10000, 33000, 100000]
  materials.interface_bonds: [series, matrix]
