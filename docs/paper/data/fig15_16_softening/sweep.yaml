# the sweep file /work/wt/softfigs/scenarios/paper/fig15_16_softening.yaml as last run into this folder
# Figures 15-16 under `failure.rule: softening` (docs/softening.md), beside the paper's rule of
# fig14_15_16.yaml: its damaged runs alone (Figure 14's undamaged runs do not depend on the failure
# rule), the same two-phase samples (two_phase.yaml: 10,000 elements, the series interface rule,
# 0-45 % inclusions in steps of 5 %, seeds 1-4), the same stages and rates (the sweep's: 0.05 K
# per iteration; docs/paper-reproduction.md, "The softening rule against the rate", puts this rule's
# damaged E_M at 10,000 elements about 3 % under its 1/8-rate value), with the glass calibrated
# under this rule at 10,000 elements (../materials/glass_softening.yaml: sigma_f_mu 30.102 MPa,
# sigma_M_f 50.19 MPa). The single `~` of materials.matrix.sigma_f_mu_Pa (the material file's
# value) keeps the run ids and the study's columns those of fig14_15_16.yaml's damaged runs.
#   nice -n 10 build/bin/thermodem sweep scenarios/paper/fig15_16_softening.yaml --out out/paper/fig15_16_softening --jobs 1 --threads-per-run 1
#   /usr/bin/python3 tools/plot_paper.py out/paper/fig14_15_16 --softening out/paper/fig15_16_softening
scenario: two_phase.yaml
set:
  materials.matrix.file: ../materials/glass_softening.yaml
  failure.rule: softening
vary:
  materials.matrix.sigma_f_mu_Pa: [~]
  sample.inclusions.volume_fraction: [0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45]
  seed: [1, 2, 3, 4]
