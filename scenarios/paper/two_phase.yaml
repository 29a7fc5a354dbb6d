# The two-phase sample of the paper's sections 6-7 (Figures 14-16), the base of
# fig14_15_16.yaml: alumina inclusions (mean radius 250 um
# +- 10 %) in glass, 10,000 elements in the 2.2 mm cube, cooled from 450 C to 20 C at
# 0.05 K per iteration, relaxed, then a frozen (non-destructive) tensile test for E_M.
# As given, the glass bonds break (Figures 15-16) and the alumina's do not; for Figure 14 the
# sweep makes the glass unbreakable too. It varies the inclusion fraction and the seed.
# Three regressions of the strain against T: over the whole cooling (Figure 14's CTE), over
# 450 -> 300 C (the undamaged regime of Figure 16) and 300 -> 20 C (the damaged one, the CTE
# of Figure 15, as the paper takes it). summary.json also holds alpha_M_per_K, the secant
# CTE of the whole cooling.
name: paper_two_phase
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  # The interface rule of Figures 14-16, in this one place. As in
  # scenarios/validation/: two half-beams in series (glass half, alumina half), not the
  # paper's all-glass bond (`matrix`), because an inclusion holds ~50 elements here (the
  # paper: ~200), a third of its bonds are interface bonds, and all-glass ones make it a
  # softer, smaller inclusion (docs/runs.md, "Interface bonds"; the resolution study of
  # docs/paper-reproduction.md decides it).
  interface_bonds: series
reference:   # paper Table 1
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.05
      relax_iterations: 2000
      fits:
        - {key: alpha_M_fit_per_K, from_K: 723.15, to_K: 293.15}
        - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
        - {key: alpha_M_damaged_per_K, from_K: 573.15, to_K: 293.15}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 100}
