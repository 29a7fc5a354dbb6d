# The critical quench dT of the calibrated glass from one command: quench_glass.yaml (the
# 2.2 mm cube bonded at 293.15 K + dT, every face quenched into water at 293.15 K at
# h = 3e4 W/(m^2 K), Biot 33; then the cool-down, a frozen tensile test for the retained E_M,
# stages[3], and a tensile test to failure for the retained strength, stages[4]) at 9 dT from
# 0 to 200 K, on 2,000 elements (one sample, seed 1). The first break of the quench, if any,
# is stages.0.first_break_time_s; the bonds it broke stages.0.broken_bonds. docs/thermal.md,
# "Thermal shock", gives the table against Hasselman's R with Manson's Biot correction.
#   thermodem sweep scenarios/thermal_shock/critical_dT.yaml --out out/critical_dT --jobs 2
# At 10,000 elements: --set sample.build.elements=10000 (another --out; 1.3-4.2 min a run on one
# thread; docs/thermal.md has its table, dT_c in (35, 40] K).
scenario: quench_glass.yaml
set:
  sample.build.elements: 2000
vary:   # 293.15 K + dT, dT = 0, 40, 45, 50, 60, 80, 110, 150, 200 K
  temperature.initial_K: [293.15, 333.15, 338.15, 343.15, 353.15, 373.15, 403.15, 443.15, 493.15]
