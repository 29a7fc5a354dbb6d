# glass for `failure.rule: softening` at 33,000 elements (paper Table 2 targets: E_M = 72 GPa,
# nu_M = 0.23, sigma_M_f = 50 MPa), as glass_softening.yaml is the set for 10,000: the 2.2 mm
# cube, seeds 1 and 2; glass_33k.yaml's elastic set (E_mu, R_mu: E_M and nu_M do not depend on the
# failure rule), G_f = 7.8 J/m^2 (glass.yaml's), sigma_f_mu calibrated under the softening rule
# (docs/softening.md, "Calibration"; docs/paper/data/calibration_softening has the output).
# Destructive tests, means of seeds 1 and 2:
#   sigma_f_mu 31.840 MPa (glass_33k.yaml's 35.222 x 31.06 / 34.363) -> sigma_M_f 55.53 MPa (+11.1 %)
#   sigma_f_mu 28.670 MPa -> sigma_M_f 51.46 MPa (+2.9 %)
#   sigma_f_mu 27.857 MPa -> sigma_M_f 50.48 MPa (+0.95 %, within the 1 % tolerance; sd 1.18 MPa)
# The command (349 s CPU, 30 min wall on the shared machine, one thread):
#   thermodem calibrate --elastic-from scenarios/materials/glass_33k.yaml --fracture-energy 7.8
#     --failure-rule softening --start-sigma-f-mu 31.84e6 --search-elements 33000 --seeds 1 2
#     --table-elements 33000 --threads 1 --out glass_softening_33k.yaml
# From 10,000 elements (glass_softening.yaml, 30.102 MPa) sigma_f_mu falls by 7.5 %; under the
# paper's rule it rises by 2.5 % (glass.yaml -> glass_33k.yaml). Two seeds only: the mean's
# standard error is about 0.8 MPa (1.7 %). E_M and nu_M per seed agree with glass_33k.yaml's
# table to 1e-6 relative.
material:
  name: glass
  E_mu_Pa: 5.73334057e+11
  R_mu: 0.3083012
  nu_mu: 0.3
  alpha_mu_per_K: 1.16e-05
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 27857114.9
  fracture_energy_J_per_m2: 7.8
calibration:
  failure_rule: softening
  targets: {E_M_Pa: 7.2e+10, nu_M: 0.23, sigma_f_M_Pa: 50000000}
  elastic_from: scenarios/materials/glass_33k.yaml
  search_elements: [33000]
  seeds: [1, 2]
  achieved:
    - {elements: 33000, seed: 1, E_M_Pa: 7.19458202e+10, nu_M: 0.228324755, sigma_f_M_Pa: 51310848.7}
    - {elements: 33000, seed: 2, E_M_Pa: 7.20541849e+10, nu_M: 0.228155986, sigma_f_M_Pa: 49639980.2}
