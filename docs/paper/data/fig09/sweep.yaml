# the sweep file /work/main/scenarios/paper/fig09_free_expansion.yaml as last run into this folder
# Figure 9: free thermal expansion of a ~10,000-element sample, alpha_mu = 7.6e-6 /K,
# heated by 500 K at 1/20 K per iteration (10,000 iterations), then relaxed; alpha_Mx,
# alpha_My, alpha_Mz against the iterations in each run's timeseries.csv, and at the end in
# results.csv (alpha_M_per_K.x/y/z), for four samples:
#   thermodem sweep scenarios/paper/fig09_free_expansion.yaml --out out/paper/fig09 --jobs 2
scenario: ../validation/free_expansion.yaml
vary:
  seed: [1, 2, 3, 4]
