# Damaged two-phase sample under the softening failure rule (docs/softening.md), with the rate
# controller the rate study found nearest converged for that rule at 10,000 elements
# (docs/paper-reproduction.md, "The softening rule against the rate": E_M 1.1 % below the 1/8
# rate's at 0.30 times its iterations; no rate there is within 1 % of its limit on E_M, and the
# cracking guard does not warn at this one): 30 % alumina inclusions in
# glass, 10,000 elements, series interface bonds, cooled 450 -> 20 C with the ramp's rate control
# (at most 0.05 K per iteration, slowed to dT sqrt(1e-4 U / K) while the kinetic energy K exceeds
# 1e-4 of the bonds' elastic energy U, down to 1/16 of 0.05 K), then a frozen tensile test.
# The glass's sigma_f_mu is the softening rule's own calibration at 10,000 elements (31.06 MPa:
# sigma_M_f 50.30 MPa on tensile_glass_failure.yaml), its fracture energy glass.yaml's 7.8 J/m^2.
# It gives the damaged E_M (tensile stage), alpha_M over 300 -> 20 C (alpha_M_damaged_per_K),
# the crack surface per volume S_c (crack_area_density_per_m), the broken and the still
# softening bonds. The same inputs as damage_rate_control_softening_10k.yaml's run v1
# (docs/paper/data/damage_rate_control_softening_10k), whose summary it reproduces bit for bit.
#   nice -n 10 thermodem run scenarios/validation/damaged_objective_vf30.yaml --threads 1
# Measured so (seed 1, on a machine loaded some 8-fold): E_M 73.90 GPa, nu_M 0.218, alpha_M
# 9.233e-6 /K (300 -> 20 C), S_c 1,084 1/m, 6,516 broken and 16,299 softening bonds of 68,955,
# 34,472 iterations (27,163 of them the ramp, 25,360 slowed), K/U after the first break 0.0016
# (no guard warning), 1,321 s wall. The sweep's rates without the control (two_phase.yaml with
# the same settings) give 72.37 GPa, 9.175e-6 /K and 1,115 1/m in 15,909 iterations.
name: damaged_objective_vf30
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml, sigma_f_mu_Pa: 31.06e6}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series   # as in every damaged validation scenario (damaged_vf45.yaml says why)
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
failure: {rule: softening}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.05
      rate_control: {kinetic_ratio: 1.0e-4, min_fraction: 0.0625}
      relax_iterations: 2000
      fits:
        - {key: alpha_M_fit_per_K, from_K: 723.15, to_K: 293.15}
        - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
        - {key: alpha_M_damaged_per_K, from_K: 573.15, to_K: 293.15}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 100}
