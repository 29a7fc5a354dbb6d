# damage_rate_softening_10k.yaml's sample (10,000 elements, 30 % inclusions, the series rule,
# seed 1, failure.rule softening, glass sigma_f_mu 31.06 MPa) at today's largest rate, 0.05 K per
# iteration, with the ramp's rate control (stages[].dilatometry.rate_control;
# core/temperature_ramp.hpp): the increment slows to dT sqrt(kinetic_ratio U / K) while the
# kinetic energy K exceeds kinetic_ratio times the bonds' elastic energy U, down to 1/16 of
# 0.05 K. The tensile test keeps its rate (2.0e-11 m per iteration). Compared with
# damage_rate_softening_10k.yaml's fixed rates in docs/paper-reproduction.md "The damaged state
# against the loading rate".
#   nice -n 10 thermodem sweep scenarios/paper/damage_rate_control_softening_10k.yaml --out out/paper/damage_rate_control_softening_10k --jobs 1
scenario: two_phase.yaml
set:
  sample.inclusions.volume_fraction: 0.30
  materials.interface_bonds: series
  materials.matrix.sigma_f_mu_Pa: 31.06e6
  failure.rule: softening
  seed: 1
vary:   # rate_control=v1: kinetic_ratio 1e-4; v2: 3e-4
  stages[0].dilatometry.rate_control:
    - {kinetic_ratio: 1.0e-4, min_fraction: 0.0625}
    - {kinetic_ratio: 3.0e-4, min_fraction: 0.0625}
