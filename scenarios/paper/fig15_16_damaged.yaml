# Figures 15-16: damaged two-phase samples (the glass bonds break, the alumina's do not),
# 0-45 % inclusions in steps of 5 %, four samples each (paper section 7.2): the cooling
# 450 -> 20 C cracks the matrix; each run's timeseries.csv holds the strain and the broken
# bonds against T (Figure 16 at 45 %: two regimes, alpha_M_undamaged_per_K over
# 450 -> 300 C and alpha_M_damaged_per_K over 300 -> 20 C, the first break at
# stages.0.first_break_T_K), then a frozen tensile test gives the damaged E_M (Figure 15,
# with alpha_M_damaged_per_K, against the Hashin-Shtrikman bounds). 40 runs of 10,000 elements:
#   thermodem sweep scenarios/paper/fig15_16_damaged.yaml --out out/paper/fig15 --jobs 2
scenario: two_phase.yaml
vary:
  sample.inclusions.volume_fraction: [0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
  seed: [1, 2, 3, 4]
