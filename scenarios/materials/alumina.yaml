# alumina (paper Table 2 targets: E_M = 340 GPa, nu_M = 0.24, sigma_M_f = 380 MPa), for this
# code's beam. Calibrated with `thermodem calibrate` on 10,000-element samples of the 2.2 mm
# cube, seeds 1-4, frozen tensile tests to eps_xx = 1e-4:
#   R_mu 0.1 -> nu_M 0.2394 (within the 0.002 search tolerance: no R_mu step needed)
#   E_mu 2.5603e13 Pa -> E_M 340.0 GPa (the paper's Table 3: 24,560 GPa, R_mu 0.1)
# sigma_f_mu, destructive tensile tests (faces at 1e-10 m per iteration), means of seeds 1-4:
#   sigma_f_mu 127 MPa   -> sigma_M_f 203.17 MPa; scaled linearly to the 380 MPa target:
#   sigma_f_mu 237.5 MPa -> sigma_M_f 375.50 MPa (1.2 % below the target, within 5 %)
# The table after calibration (per seed, below) comes from
#   thermodem calibrate --check scenarios/materials/alumina.yaml --E 340e9 --nu 0.24 --sigma-f 380e6 --table-elements 10000
material:
  name: alumina
  E_mu_Pa: 2.5603e13
  R_mu: 0.1
  nu_mu: 0.3
  alpha_mu_per_K: 7.6e-6
  density_kg_per_m3: 3970
  sigma_f_mu_Pa: 237.5e6
calibration:
  targets: {E_M_Pa: 340.0e9, nu_M: 0.24, sigma_f_M_Pa: 380.0e6}
  search_elements: [10000]
  seeds: [1, 2, 3, 4]
  achieved: [{elements: 10000, E_M_Pa: 340.0e9, nu_M: 0.2394, sigma_f_M_Pa: 375.50e6}]
  status: calibrated on 10,000 elements (means of four seeds); per-seed table below
  table:   # `thermodem calibrate --check` after calibration: elements, seed, E_M [Pa], nu_M, sigma_M_f [Pa]
    - {elements: 10000, seed: 1, E_M_Pa: 339.150e9, nu_M: 0.2390, sigma_f_M_Pa: 377.163e6}
    - {elements: 10000, seed: 2, E_M_Pa: 339.393e9, nu_M: 0.2396, sigma_f_M_Pa: 378.445e6}
    - {elements: 10000, seed: 3, E_M_Pa: 340.008e9, nu_M: 0.2392, sigma_f_M_Pa: 380.532e6}
    - {elements: 10000, seed: 4, E_M_Pa: 341.428e9, nu_M: 0.2399, sigma_f_M_Pa: 362.944e6}
