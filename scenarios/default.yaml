# The bundled default (`thermodem run` with no argument): a small two-phase sample, 30 %
# alumina inclusions in glass, cooled from 450 C to 20 C at 0.05 K per iteration; the glass
# bonds break where the thermal mismatch pulls them apart (paper sections 6.2-7). Then a
# frozen tensile test measures the damaged E_M. Printed beside the Hashin-Shtrikman bounds.
# Materials: the calibrated sets of scenarios/materials/ (inlined, so that the bundled copy
# runs from any folder).
name: default
seed: 1
sample:
  build: {elements: 2000, box_side_m: 1.2866e-3}   # the element size of 10,000 in 2.2 mm
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
  interface_bonds: series   # a glass and an alumina half-beam in series (docs/runs.md, "Interface bonds")
reference:   # paper Table 1
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {scheme: velocity_verlet, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.05
      relax_iterations: 1000
      fits:
        - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
        - {key: alpha_M_per_K, from_K: 573.15, to_K: 293.15}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 100, snapshots_every_iterations: 4000}   # ParaView: snapshots/snapshots.pvd
