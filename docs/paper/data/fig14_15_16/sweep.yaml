# the sweep file /work/main/scenarios/paper/fig14_15_16.yaml as last run into this folder
# Figures 14-16 from one command: two-phase samples with 0-45 % inclusions in steps of 5 %,
# four samples each (paper section 7), 80 runs of 10,000 elements (two_phase.yaml), each
# cooled 450 -> 20 C, then tested in frozen tension:
#   materials.matrix.sigma_f_mu_Pa = inf: undamaged, both phases unbreakable (Figure 14):
#     alpha_M_fit_per_K (the regression over the whole cooling) and E_M_Pa against the
#     Hashin-Shtrikman bounds (E_lower_Pa, E_upper_Pa, alpha_lower_per_K, alpha_upper_per_K);
#   ~ (the base's, the calibrated glass of ../materials/glass.yaml): the glass bonds break as
#     the mismatch pulls them apart (Figures 15-16): the damaged E_M_Pa and
#     alpha_M_damaged_per_K (300 -> 20 C, as the paper takes it) against the bounds; each
#     run's timeseries.csv holds the strain and the broken bonds against T (Figure 16 at
#     45 %: alpha_M_undamaged_per_K over 450 -> 300 C, the first break at
#     stages.0.first_break_T_K).
#   thermodem sweep scenarios/paper/fig14_15_16.yaml --out out/paper/fig14_15_16 --jobs 2
# One figure alone: --set materials.matrix.sigma_f_mu_Pa=inf (Figure 14) or =~ (15-16).
scenario: two_phase.yaml
vary:
  materials.matrix.sigma_f_mu_Pa: [inf, ~]
  sample.inclusions.volume_fraction: [0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
  seed: [1, 2, 3, 4]
