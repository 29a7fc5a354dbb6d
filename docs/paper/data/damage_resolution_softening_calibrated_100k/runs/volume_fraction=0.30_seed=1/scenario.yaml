# run volume_fraction=0.30_seed=1 of a thermodem sweep: the base scenario with sample.build.elements=100000, materials.interface_bonds=series, materials.matrix.file=../materials/glass_softening_100k.yaml, failure.rule=softening, stages[0].dilatometry.dT_per_iteration_K=0.0058, stages[0].dilatometry.relax_iterations=4310, stages[1].tensile.displacement_per_iteration_m=0.2325e-11, sample.inclusions.volume_fraction=0.30, seed=1
# with overrides applied
name: paper_two_phase
seed: 1
sample:
  build: {elements: 100000, box_side_m: 2.2e-3}
  inclusions: {volume_fraction: 0.30, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../../inputs/glass_softening_100k-03b0c7ab9c7df6e5.yaml}
  inclusion: {file: ../../inputs/alumina-b96d1b608c556fb0.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.0058
      relax_iterations: 4310
      fits:
        - {key: alpha_M_fit_per_K, from_K: 723.15, to_K: 293.15}
        - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
        - {key: alpha_M_damaged_per_K, from_K: 573.15, to_K: 293.15}
  - tensile: {displacement_per_iteration_m: 0.2325e-11, max_strain: 1.0e-4, frozen: true}
output: {every_iterations: 100}
failure:
  rule: softening
