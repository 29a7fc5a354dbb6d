# run elements=10000_seed=3 of a thermodem sweep: the base scenario with sample.build.elements=10000, seed=3
# with overrides applied
name: paper_tensile_glass
seed: 3
sample:
  build: {elements: 10000, box_side_m: 2.2e-3}
materials:
  matrix: {file: ../../inputs/glass-775f0f9a00844fd9.yaml}
integrator: {local_damping: 0.3}
temperature: {initial_K: 293.15}
stages:
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
  - relax: {iterations: 2000}
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 0.02}
output: {every_iterations: 50}
