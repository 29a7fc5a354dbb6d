# Thread-determinism check on a big damaged two-phase sample:
#   tools/check_thread_identity.sh scenarios/benchmarks/damaged_vf45_1M.yaml
# The materials and inclusions of validation/damaged_vf45.yaml (45 % alumina, 250 um, in
# breakable glass; series interface bonds) on 1,000,000 elements of the same element size: the
# 10,000-in-2.2-mm cube scaled by (N / 10,000)^(1/3), side 10.2115e-3 m. A fast cooling, so that
# the run is short but breaks bonds: 450 -> 300 C in 15 master steps of 10 K, ramped at 0.5 K
# per iteration and relaxed for at most 20 iterations (600 iterations in all; the validation
# scenarios ramp at 0.05 K per iteration). Not a physics result: this ramp is far from
# quasi-static, bonds start to break after 10 K (at 0.05 K per iteration: after ~100 K) and
# about a third of them are broken at the end (10,000 elements: 21,929 of 68,955).
name: damaged_vf45_1M
seed: 1
sample:
  build: {elements: 1000000, box_side_m: 10.2115e-3}
  inclusions: {volume_fraction: 0.45, mean_radius_m: 250.0e-6, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
  interface_bonds: series
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - schedule:
      points: [[0, 723.15], [150, 573.15]]
      master_step_s: 10
      max_dT_per_iteration_K: 0.5
      relaxation: every_step
      relax_max_iterations: 20
