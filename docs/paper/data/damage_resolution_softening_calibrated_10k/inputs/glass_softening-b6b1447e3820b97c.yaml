# glass for `failure.rule: softening` (paper Table 2 targets: E_M = 72 GPa, nu_M = 0.23,
# sigma_M_f = 50 MPa), on 10,000-element samples of the 2.2 mm cube, seeds 1-4: glass.yaml's
# elastic set (E_mu, R_mu: E_M and nu_M do not depend on the failure rule) and its G_f = 7.8 J/m^2,
# with sigma_f_mu calibrated under the softening rule (docs/softening.md, "Calibration";
# docs/paper/data/calibration_softening has the output). Destructive tests, means of seeds 1-4:
#   sigma_f_mu 31.060 MPa -> sigma_M_f 51.06 MPa (+2.1 %); scaled to the target:
#   sigma_f_mu 30.414 MPa -> sigma_M_f 50.52 MPa (+1.04 %, just outside the 1 % tolerance); again:
#   sigma_f_mu 30.102 MPa -> sigma_M_f 50.19 MPa (+0.38 %, sd 0.83 MPa between the seeds)
# The command (186 s CPU, 24 min wall on the shared machine, one thread):
#   thermodem calibrate --elastic-from scenarios/materials/glass.yaml --failure-rule softening
#     --start-sigma-f-mu 31.06e6 --search-elements 10000 --seeds 1 2 3 4 --table-elements 10000
#     --threads 1 --out glass_softening.yaml
# Under the paper's rule glass.yaml's 34.363 MPa gives the same 50 MPa: the softening rule needs
# sigma_f_mu 12.4 % lower. E_M and nu_M per seed (below) equal glass.yaml's table (72.085, 72.315,
# 71.547, 72.053 GPa): the frozen tests are the same.
material:
  name: glass
  E_mu_Pa: 7.60123451e+11
  R_mu: 0.268088
  nu_mu: 0.3
  alpha_mu_per_K: 1.16e-05
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 30101698.6
  conductivity_W_per_m_K: 1
  specific_heat_J_per_kg_K: 840
  fracture_energy_J_per_m2: 7.8
calibration:
  failure_rule: softening
  targets: {E_M_Pa: 7.2e+10, nu_M: 0.23, sigma_f_M_Pa: 50000000}
  elastic_from: scenarios/materials/glass.yaml
  search_elements: [10000]
  seeds: [1, 2, 3, 4]
  achieved:
    - {elements: 10000, seed: 1, E_M_Pa: 7.20852711e+10, nu_M: 0.229686567, sigma_f_M_Pa: 49764352.1}
    - {elements: 10000, seed: 2, E_M_Pa: 7.23149309e+10, nu_M: 0.231610721, sigma_f_M_Pa: 51164688.3}
    - {elements: 10000, seed: 3, E_M_Pa: 7.15467434e+10, nu_M: 0.23007494, sigma_f_M_Pa: 50539677.7}
    - {elements: 10000, seed: 4, E_M_Pa: 7.20533308e+10, nu_M: 0.229368527, sigma_f_M_Pa: 49301149.5}
