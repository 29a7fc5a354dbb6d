# Figure 14: undamaged two-phase samples (both phases unbreakable), 0-45 % inclusions in
# steps of 5 %, four samples each (paper section 7.1): alpha_M from the cooling 450 -> 20 C
# (alpha_M_fit_per_K, the regression over the whole range), then E_M from a frozen tensile
# test, against the Hashin-Shtrikman bounds (E_lower_Pa, E_upper_Pa, alpha_lower_per_K,
# alpha_upper_per_K in the same rows). 40 runs of 10,000 elements:
#   thermodem sweep scenarios/paper/fig14_undamaged.yaml --out out/paper/fig14 --jobs 2
scenario: two_phase.yaml
set:
  materials.matrix.sigma_f_mu_Pa: inf
vary:
  sample.inclusions.volume_fraction: [0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
  seed: [1, 2, 3, 4]
