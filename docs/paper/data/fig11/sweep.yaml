# the sweep file /work/main/scenarios/paper/fig10_11_calibration.yaml as last run into this folder
# Figures 10-11: convergence of the calibrated glass's E_M, nu_M and sigma_M_f with the
# number of elements, 2,000 to 20,000 in the same 2.2 mm cube (paper Figure 12), four
# samples each. Figure 10 is one run's tensile curves (timeseries.csv); Figure 11 the
# table.csv rows (stages.0.E_M_Pa, stages.0.nu_M, sigma_f_M_Pa: mean, sd, count). 20 runs:
#   thermodem sweep scenarios/paper/fig10_11_calibration.yaml --out out/paper/fig11 --jobs 2
scenario: tensile_glass.yaml
vary:
  sample.build.elements: [2000, 5000, 10000, 15000, 20000]
  seed: [1, 2, 3, 4]
