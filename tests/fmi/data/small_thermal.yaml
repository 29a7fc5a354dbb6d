# tests/fmi/data/small.yaml's sample in the stepper's thermal mode, for the FMI tests of the
# temperature field (test_fmi_thermal.cpp) and fmusim's quench (fmi_wrapper/README.md "Checked
# with fmusim"): 300 elements of glass with 30 % alumina, 0.68 mm, hot at 723.15 K; the faces
# x_minus and x_plus exchange with the surroundings (the FMU's T_inf and h, and each face's own
# T_inf_<face> and h_<face>), the others are adiabatic. Thermal steps of 1/64 s (exact in
# binary, so master steps of 1/16 s are four of them) of 50 iterations each.
name: fmi_small_thermal
seed: 1
sample:
  build: {elements: 300, box_side_m: 6.836e-4}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 150.0e-6, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6, conductivity_W_per_m_K: 1.0,
           specific_heat_J_per_kg_K: 840}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf, conductivity_W_per_m_K: 30,
              specific_heat_J_per_kg_K: 880}
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stepper:
  thermal: {time_step_s: 0.015625, iterations_per_step: 50, faces: [x_minus, x_plus]}
# What `thermodem run` of this file does (the FMU steps the stepper instead): the same quench at
# h 1e4 on the two faces as a thermal stage.
stages:
  - thermal:
      duration_s: 0.5
      time_step_s: 0.015625
      iterations_per_step: 50
      faces:
        x_minus: {condition: convection, h_W_per_m2_K: 1.0e4, T_inf_K: 293.15}
        x_plus: {condition: convection, h_W_per_m2_K: 1.0e4, T_inf_K: 293.15}
# A quench cracks the glass fast; the cracking guard's K / U threshold is for slow coolings.
guards: {cracking_kinetic_ratio: inf}
