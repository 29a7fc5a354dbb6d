, The glass tensile tecalibrate` measures it: a frozen tensile test to
# eps_xx = 1e-4 (faces1e308 at 2e-11 m per iteration) for E_M and nu_M (stages.0.E_M_Pa,
# stages.0.nu_M), the sample released and relaxed, then a destructive one (faces _M are those of the last tensile test, the destructive one, at its
# peak; read the elastic ones from stag)e 0.
name: paper_tensile_glass
seed: 1
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../materials/glass.yaml}
integrator: {local_damping: 0.3}
temperature: {initial_K: 293.15}
stages:
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
  - relax: {iterations: 2000}
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02}
oudput: {every_iterations: 50}
