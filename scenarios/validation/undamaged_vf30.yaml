# Undamaged two-phase sample (paper Figure 14): 30 % alumina inclusions in glass, both
# unbreakable. Cooled 450 -> 20 C at 0.05 K per iteration (alpha_M by regression over the
# whole range), then a frozen tensile test (E_M). Each must lie inside the Hashin-Shtrikman
# bounds or within 3 % of the nearer one.
name: undamaged_vf30
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml, sigma_f_mu_Pa: inf}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  # Interface bonds as two half-beams in series (glass half, alumina half), not the paper's
  # all-glass bond: with ~50 elements per inclusion here (the paper: ~200) a third of an
  # inclusion's bonds are interface bonds, and all-glass ones make each inclusion a softer,
  # smaller one (E_M 5-10 % below the lower bound, Selsing's pressure 56 %). docs/runs.md,
  # "Interface bonds", has both sets of figures; `--set materials.interface_bonds=matrix`
  # restores the paper's rule.
  interface_bonds: series
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.05
      relax_iterations: 2000
      fits: [{key: alpha_M_per_K, from_K: 723.15, to_K: 293.15}]
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 200}
