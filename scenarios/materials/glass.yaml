# glass (paper Table 2 targets: E_M = 72 GPa, nu_M = 0.23, sigma_M_f = 50 MPa), for this
# code's beam (ARCHITECTURE.md). Calibrated with `thermodem calibrate` (paper section 5.3) on
# 10,000-element samples of the 2.2 mm cube, seeds 1-4, frozen tensile tests to eps_xx = 1e-4:
#   R_mu 0.1     -> nu_M 0.2395 (E_mu 5.2e12 Pa: E_M 69.1 GPa, the paper's Table 3 set)
#   R_mu 0.20271 -> nu_M 0.2338
#   R_mu 0.23312 -> nu_M 0.2314 (within the 0.002 search tolerance; target within 0.01)
#   E_mu 9.6282e11 Pa -> E_M 72.0 GPa (E_M is exactly linear in E_mu)
# sigma_f_mu, destructive tensile tests (faces at 1e-10 m per iteration), means of seeds 1-4:
#   sigma_f_mu 17 MPa    -> sigma_M_f 28.08 MPa; scaled linearly to the 50 MPa target:
#   sigma_f_mu 30.27 MPa -> sigma_M_f 49.15 MPa (1.7 % below the target, within 5 %)
# The table after calibration (per seed, below) comes from
#   thermodem calibrate --check scenarios/materials/glass.yaml --table-elements 2000 5000 10000 20000
material:
  name: glass
  E_mu_Pa: 9.6282e11
  R_mu: 0.23312
  nu_mu: 0.3
  alpha_mu_per_K: 11.6e-6
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 30.27e6
calibration:
  targets: {E_M_Pa: 72.0e9, nu_M: 0.23, sigma_f_M_Pa: 50.0e6}
  search_elements: [10000]
  seeds: [1, 2, 3, 4]
  achieved: [{elements: 10000, E_M_Pa: 72.0e9, nu_M: 0.2314, sigma_f_M_Pa: 49.15e6}]
  status: calibrated on 10,000 elements (means of four seeds); per-seed table below
  table:   # `thermodem calibrate --check` after calibration: elements, seed, E_M [Pa], nu_M, sigma_M_f [Pa]
    - {elements: 2000, seed: 1, E_M_Pa: 78.505e9, nu_M: 0.2262, sigma_f_M_Pa: 55.214e6}
    - {elements: 2000, seed: 2, E_M_Pa: 76.944e9, nu_M: 0.2270, sigma_f_M_Pa: 55.369e6}
    - {elements: 2000, seed: 3, E_M_Pa: 78.167e9, nu_M: 0.2251, sigma_f_M_Pa: 48.670e6}
    - {elements: 2000, seed: 4, E_M_Pa: 78.591e9, nu_M: 0.2260, sigma_f_M_Pa: 56.414e6}
    - {elements: 5000, seed: 1, E_M_Pa: 74.402e9, nu_M: 0.2299, sigma_f_M_Pa: 50.184e6}
    - {elements: 5000, seed: 2, E_M_Pa: 74.426e9, nu_M: 0.2312, sigma_f_M_Pa: 52.988e6}
    - {elements: 5000, seed: 3, E_M_Pa: 74.579e9, nu_M: 0.2304, sigma_f_M_Pa: 52.776e6}
    - {elements: 5000, seed: 4, E_M_Pa: 74.217e9, nu_M: 0.2303, sigma_f_M_Pa: 52.372e6}
    - {elements: 10000, seed: 1, E_M_Pa: 71.780e9, nu_M: 0.2310, sigma_f_M_Pa: 49.682e6}
    - {elements: 10000, seed: 2, E_M_Pa: 71.869e9, nu_M: 0.2316, sigma_f_M_Pa: 49.297e6}
    - {elements: 10000, seed: 3, E_M_Pa: 72.060e9, nu_M: 0.2312, sigma_f_M_Pa: 49.271e6}
    - {elements: 10000, seed: 4, E_M_Pa: 72.293e9, nu_M: 0.2318, sigma_f_M_Pa: 48.268e6}
    - {elements: 20000, seed: 1, E_M_Pa: 70.564e9, nu_M: 0.2330, sigma_f_M_Pa: 47.936e6}
    - {elements: 20000, seed: 2, E_M_Pa: 70.712e9, nu_M: 0.2325, sigma_f_M_Pa: 47.772e6}
    - {elements: 20000, seed: 3, E_M_Pa: 70.440e9, nu_M: 0.2326, sigma_f_M_Pa: 46.885e6}
    - {elements: 20000, seed: 4, E_M_Pa: 70.637e9, nu_M: 0.2330, sigma_f_M_Pa: 45.032e6}
