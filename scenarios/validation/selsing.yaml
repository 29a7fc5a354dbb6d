# Selsing check (paper eq. 2-3): one unbreakable alumina inclusion (radius 250 um, 0.6 % of
# the 2.2 mm cube) in unbreakable glass, cooled by 430 K from 450 C. The mean hydrostatic
# stress of the inclusion's elements must equal -p of eq. (2) within 10 %, p from Table 1.
name: selsing
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {centred_single: true, mean_radius_m: 250.0e-6}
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
  - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.05, relax_iterations: 6000}
output: {every_iterations: 200}
