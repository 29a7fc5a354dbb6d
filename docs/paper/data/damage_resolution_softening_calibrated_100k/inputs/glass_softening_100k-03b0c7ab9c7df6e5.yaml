# glass for `failure.rule: softening` at 100,000 elements (paper Table 2 targets: E_M = 72 GPa,
# nu_M = 0.23, sigma_M_f = 50 MPa), as glass_softening.yaml is the set for 10,000 and
# glass_softening_33k.yaml for 33,000: the 2.2 mm cube, seeds 1 and 2, G_f = 7.8 J/m^2
# (glass.yaml's); the elastic set and sigma_f_mu calibrated together on 100,000-element samples
# (docs/softening.md, "Calibration"; docs/paper/data/calibration_softening has the output),
# started from glass_softening_33k.yaml's elastic set and sigma_f_mu 25.8 MPa (27.857 MPa scaled
# by the 10k -> 33k ratio, 0.9254). Means of seeds 1 and 2:
#   R_mu 0.30830 -> nu_M 0.2282 (within the 0.002 search tolerance), E_M 71.95 GPa
#   E_mu 5.7333e11 -> 5.7375e11 Pa -> E_M 72.0 GPa (E_M is exactly linear in E_mu)
#   sigma_f_mu 25.800 MPa -> sigma_M_f 49.71 MPa (-0.58 %, within the 1 % tolerance; sd 0.48 MPa)
# The command (854 s CPU, one thread, beside one other run on the 2-core machine):
#   thermodem calibrate --name glass --E 72e9 --nu 0.23 --sigma-f 50e6 --alpha 11.6e-6
#     --density 2570 --start-E-mu 5.73334057e11 --start-R-mu 0.3083012 --start-sigma-f-mu 25.8e6
#     --failure-rule softening --fracture-energy 7.8 --search-elements 100000 --seeds 1 2
#     --table-elements 100000 --threads 1 --out glass_softening_100k.yaml
# From 33,000 elements sigma_f_mu falls by 7.4 % (27.857 -> 25.800 MPa), as from 10,000 to 33,000
# (7.5 %); the elastic set moves by 0.07 % (E_mu) and not at all (R_mu).
material:
  name: glass
  E_mu_Pa: 5.73752409e+11
  R_mu: 0.3083012
  nu_mu: 0.3
  alpha_mu_per_K: 1.16e-05
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 25800000
  fracture_energy_J_per_m2: 7.8
calibration:
  failure_rule: softening
  targets: {E_M_Pa: 7.2e+10, nu_M: 0.23, sigma_f_M_Pa: 50000000}
  search_elements: [100000]
  seeds: [1, 2]
  achieved:
    - {elements: 100000, seed: 1, E_M_Pa: 7.20622565e+10, nu_M: 0.228233205, sigma_f_M_Pa: 50052664.3}
    - {elements: 100000, seed: 2, E_M_Pa: 7.19377029e+10, nu_M: 0.228121569, sigma_f_M_Pa: 49370377.5}
