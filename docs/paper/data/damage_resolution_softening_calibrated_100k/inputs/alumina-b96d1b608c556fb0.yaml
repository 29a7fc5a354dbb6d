# alumina (paper Table 2 targets: E_M = 340 GPa, nu_M = 0.24, sigma_M_f = 380 MPa), for this
# code's beam. Calibrated with `thermodem calibrate` (paper section 5.3) on 10,000-element
# samples of the 2.2 mm cube (periodic packing cut along the faces, the default), seeds 1-4,
# frozen tensile tests to eps_xx = 1e-4:
#   R_mu 0.1 -> nu_M 0.2409 (within the 0.002 search tolerance: no R_mu step needed)
#   E_mu 2.5603e13 Pa (the set calibrated on wall-packed samples) -> E_M 321.3 GPa;
#   E_mu 2.7092e13 Pa -> E_M 340.0 GPa (E_M is exactly linear in E_mu)
# sigma_f_mu, destructive tensile tests (faces at 1e-10 m per iteration), means of seeds 1-4:
#   sigma_f_mu 237.5 MPa -> sigma_M_f 329.52 MPa; scaled linearly to the 380 MPa target:
#   sigma_f_mu 273.89 MPa -> sigma_M_f 377.56 MPa (0.6 % below the target, within 5 %)
# The command (797 s, one thread):
#   thermodem calibrate --name alumina --E 340e9 --nu 0.24 --sigma-f 380e6 --alpha 7.6e-6
#     --density 3970 --start-E-mu 2.5603e13 --start-R-mu 0.1 --start-sigma-f-mu 237.5e6
#     --search-elements 10000 --table-elements 10000 --threads 1
material:
  name: alumina
  E_mu_Pa: 2.70917356e+13
  R_mu: 0.1
  nu_mu: 0.3
  alpha_mu_per_K: 7.6e-6
  density_kg_per_m3: 3970
  sigma_f_mu_Pa: 273.886291e6
  conductivity_W_per_m_K: 30     # heat conduction (docs/thermal.md: values and sources)
  specific_heat_J_per_kg_K: 880
  # G_f = K_Ic^2 / E = (3.5 MPa m^0.5)^2 / 340 GPa, for failure.rule: softening (docs/softening.md)
  fracture_energy_J_per_m2: 36
calibration:
  targets: {E_M_Pa: 340.0e9, nu_M: 0.24, sigma_f_M_Pa: 380.0e6}
  search_elements: [10000]
  seeds: [1, 2, 3, 4]
  achieved: [{elements: 10000, E_M_Pa: 340.0e9, nu_M: 0.2409, sigma_f_M_Pa: 377.56e6}]
  status: calibrated on 10,000 elements (means of four seeds); per-seed table below
  table:   # elements, seed, E_M [Pa], nu_M, sigma_M_f [Pa], as calibrate printed them after the search
    - {elements: 10000, seed: 1, E_M_Pa: 340.383e9, nu_M: 0.2404, sigma_f_M_Pa: 387.105e6}
    - {elements: 10000, seed: 2, E_M_Pa: 341.691e9, nu_M: 0.2424, sigma_f_M_Pa: 376.817e6}
    - {elements: 10000, seed: 3, E_M_Pa: 337.731e9, nu_M: 0.2407, sigma_f_M_Pa: 387.582e6}
    - {elements: 10000, seed: 4, E_M_Pa: 340.194e9, nu_M: 0.2400, sigma_f_M_Pa: 358.725e6}
