# glass (paper Table 2 targets: E_M = 72 GPa, nu_M = 0.23, sigma_M_f = 50 MPa), for this
# code's beam (ARCHITECTURE.md). Calibrated with `thermodem calibrate` (paper section 5.3) on
# 10,000-element samples of the 2.2 mm cube (periodic packing cut along the faces, the default),
# seeds 1-4, frozen tensile tests to eps_xx = 1e-4:
#   R_mu 0.23312 (the set calibrated on wall-packed samples) -> nu_M 0.2332, E_M 68.06 GPa
#   R_mu 0.26809 -> nu_M 0.2302 (within the 0.002 search tolerance)
#   E_mu 7.6012e11 Pa -> E_M 72.0 GPa (E_M is exactly linear in E_mu)
# sigma_f_mu, destructive tensile tests (faces at 1e-10 m per iteration), means of seeds 1-4:
#   sigma_f_mu 30.27 MPa -> sigma_M_f 44.04 MPa; scaled linearly to the 50 MPa target:
#   sigma_f_mu 34.363 MPa -> sigma_M_f 50.02 MPa (within 5 %)
# The command (637 s, one thread):
#   thermodem calibrate --name glass --E 72e9 --nu 0.23 --sigma-f 50e6 --alpha 11.6e-6
#     --density 2570 --start-E-mu 9.6282e11 --start-R-mu 0.23312 --start-sigma-f-mu 30.27e6
#     --search-elements 10000 --table-elements 10000 --threads 1
# The table after calibration (per seed, below) comes from that command (10,000) and from
#   thermodem calibrate --check scenarios/materials/glass.yaml --table-elements 2000 5000 (136 s)
#   thermodem calibrate --check scenarios/materials/glass.yaml --table-elements 20000 (348 s)
# Means: 2,000 73.72 GPa, 0.2282, 54.08 MPa; 5,000 72.55 GPa, 0.2303, 50.62 MPa; 10,000
# 72.00 GPa, 0.2302, 50.02 MPa; 20,000 71.29 GPa, 0.2316, 48.10 MPa. On wall-packed samples
# (the calibration before) they were 78.05, 74.41, 72.00 and 70.59 GPa: the periodic packing's
# bulk does not change with the size, and the spread of E_M from 2,000 to 20,000 elements fell
# from 10.6 % to 3.4 %.
material:
  name: glass
  E_mu_Pa: 7.60123451e11
  R_mu: 0.268088
  nu_mu: 0.3
  alpha_mu_per_K: 11.6e-6
  density_kg_per_m3: 2570
  sigma_f_mu_Pa: 34.3628872e6
  conductivity_W_per_m_K: 1.0     # heat conduction (docs/thermal.md: values and sources)
  specific_heat_J_per_kg_K: 840
  # G_f = K_Ic^2 / E = (0.75 MPa m^0.5)^2 / 72 GPa, for failure.rule: softening (docs/softening.md)
  fracture_energy_J_per_m2: 7.8
calibration:
  targets: {E_M_Pa: 72.0e9, nu_M: 0.23, sigma_f_M_Pa: 50.0e6}
  search_elements: [10000]
  seeds: [1, 2, 3, 4]
  achieved: [{elements: 10000, E_M_Pa: 72.0e9, nu_M: 0.2302, sigma_f_M_Pa: 50.02e6}]
  status: calibrated on 10,000 elements (means of four seeds); per-seed table below
  table:   # elements, seed, E_M [Pa], nu_M, sigma_M_f [Pa]
    - {elements: 2000, seed: 1, E_M_Pa: 73.978e9, nu_M: 0.2284, sigma_f_M_Pa: 50.486e6}
    - {elements: 2000, seed: 2, E_M_Pa: 74.082e9, nu_M: 0.2283, sigma_f_M_Pa: 60.061e6}
    - {elements: 2000, seed: 3, E_M_Pa: 74.348e9, nu_M: 0.2285, sigma_f_M_Pa: 54.106e6}
    - {elements: 2000, seed: 4, E_M_Pa: 72.456e9, nu_M: 0.2274, sigma_f_M_Pa: 51.673e6}
    - {elements: 5000, seed: 1, E_M_Pa: 72.384e9, nu_M: 0.2303, sigma_f_M_Pa: 50.814e6}
    - {elements: 5000, seed: 2, E_M_Pa: 72.893e9, nu_M: 0.2300, sigma_f_M_Pa: 52.518e6}
    - {elements: 5000, seed: 3, E_M_Pa: 72.577e9, nu_M: 0.2315, sigma_f_M_Pa: 50.089e6}
    - {elements: 5000, seed: 4, E_M_Pa: 72.356e9, nu_M: 0.2296, sigma_f_M_Pa: 49.057e6}
    - {elements: 10000, seed: 1, E_M_Pa: 72.085e9, nu_M: 0.2297, sigma_f_M_Pa: 50.543e6}
    - {elements: 10000, seed: 2, E_M_Pa: 72.315e9, nu_M: 0.2316, sigma_f_M_Pa: 50.065e6}
    - {elements: 10000, seed: 3, E_M_Pa: 71.547e9, nu_M: 0.2301, sigma_f_M_Pa: 50.935e6}
    - {elements: 10000, seed: 4, E_M_Pa: 72.053e9, nu_M: 0.2294, sigma_f_M_Pa: 48.528e6}
    - {elements: 20000, seed: 1, E_M_Pa: 71.387e9, nu_M: 0.2320, sigma_f_M_Pa: 48.971e6}
    - {elements: 20000, seed: 2, E_M_Pa: 71.180e9, nu_M: 0.2311, sigma_f_M_Pa: 45.853e6}
    - {elements: 20000, seed: 3, E_M_Pa: 71.256e9, nu_M: 0.2312, sigma_f_M_Pa: 50.386e6}
    - {elements: 20000, seed: 4, E_M_Pa: 71.319e9, nu_M: 0.2320, sigma_f_M_Pa: 47.181e6}
