# glass calibrated at 33,000 elements (paper Table 2 targets: E_M = 72 GPa, nu_M = 0.23,
# sigma_M_f = 50 MPa), for this code's beam (ARCHITECTURE.md): the set for 33,000-element samples
# of the 2.2 mm cube (periodic packing cut along the faces, the default), as glass.yaml is the
# set for 10,000. Calibrated with `thermodem calibrate` (paper section 5.3) on seeds 1 and 2,
# started from glass.yaml's values (docs/paper/data/calibration_33k has the output):
#   R_mu 0.26809 (glass.yaml) -> nu_M 0.2322, E_M 71.12 GPa: nu_M 0.0022 above the target,
#     outside the 0.002 search tolerance; one step:
#   R_mu 0.30830 -> nu_M 0.2282 (within the tolerance)
#   E_mu 7.6012e11 -> 5.7333e11 Pa -> E_M 72.0 GPa (E_M is exactly linear in E_mu)
#   sigma_f_mu 34.363 MPa (glass.yaml) -> sigma_M_f 48.78 MPa; scaled to the target:
#   sigma_f_mu 35.222 MPa -> sigma_M_f 49.99 MPa (within the 1 % tolerance)
# The command (2413 s, one thread, the machine shared):
#   thermodem calibrate --name glass --E 72e9 --nu 0.23 --sigma-f 50e6 --alpha 11.6e-6
#     --density 2570 --start-E-mu 7.60123451e11 --start-R-mu 0.268088 --start-sigma-f-mu 34.3628872e6
#     --search-elements 33000 --seeds 1 2 --table-elements 33000 --threads 1
# The table after calibration (per seed, below): mean 72.00 GPa, 0.2282, 49.99 MPa (sd 0.08 GPa,
# 0.0001, 2.12 MPa). glass.yaml at 33,000 elements, the same seeds
# (`thermodem calibrate --check scenarios/materials/glass.yaml --table-elements 33000 --seeds 1 2`):
# 71.12 GPa, 0.2322, 48.21 MPa (-1.2 %, +0.0022, -3.6 %). Two seeds only: sigma_M_f's spread
# between seeds (sd 2.1 MPa) is larger than the correction (+2.5 % of sigma_f_mu).
material:
  name: glass
  E_mu_Pa: 5.73334057e+11
  R_mu: 0.3083012
  nu_mu: 0.3
  alpha_mu_per_K: 1.16e-05
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 35221956.7
calibration:
  targets: {E_M_Pa: 7.2e+10, nu_M: 0.23, sigma_f_M_Pa: 50000000}
  search_elements: [33000]
  seeds: [1, 2]
  achieved: [{elements: 33000, E_M_Pa: 72.0e9, nu_M: 0.2282, sigma_f_M_Pa: 49.99e6}]
  status: calibrated on 33,000 elements (means of two seeds); per-seed table below
  table:   # elements, seed, E_M [Pa], nu_M, sigma_M_f [Pa]
    - {elements: 33000, seed: 1, E_M_Pa: 7.19458727e+10, nu_M: 0.228324936, sigma_f_M_Pa: 51489301.6}
    - {elements: 33000, seed: 2, E_M_Pa: 7.2054103e+10, nu_M: 0.228156179, sigma_f_M_Pa: 48494398.1}
