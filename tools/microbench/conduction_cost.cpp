// The conduction's cost against the mechanics' (docs/thermal.md, "Cost"); not run by CI.
//
//   conduction_cost SCENARIO [KEY=VALUE ...]
//
// On the scenario's engine, one thread, CPU time (CLOCK_PROCESS_CPUTIME_ID), each the best of
// nine: side by side (in turn, on three engines of the sample) a mechanical iteration in the
// uniform mode, the same under a temperature field (each bond's free length from its ends' mean
// temperature) and an iteration coupled to an explicit conduction step on the engine's own field
// (ThermalNetwork::step(Engine&, dt), the stage's faces with T_inf at the bonding temperature, so
// that the field relaxes towards it). The field is 10 K below the bonding temperature at the
// faces, under the sample's crack onset: the three engines do the same mechanical work, no bond
// breaking while they are timed (checked: a bond broken on any of them fails the benchmark); then
// one step of the scenario's first thermal stage as it runs (an implicit step on the engine's
// field, the static equilibrium by the runners' linear method and the stage's iterations) against
// the same mechanics in the uniform mode. Also the network's build and the static solver's set-up.
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/static/static_solver.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The best of kRepeats timings of `job`, divided by `count` [s]: the least disturbed by the
// other processes on a shared machine.
constexpr int kRepeats = 9;
double best_of(const std::function<void()>& job, double count) {
  double best = 1e300;
  for (int k = 0; k < kRepeats; ++k) {
    const double t0 = cpu_now();
    job();
    best = std::min(best, cpu_now() - t0);
  }
  return best / count;
}

// The same for several jobs taken in turn (job 0, 1, ..., 0, 1, ...): side by side, so that a
// change in the machine's load falls on all of them alike.
std::vector<double> best_of_each(const std::vector<std::function<void()>>& jobs, double count) {
  std::vector<double> best(jobs.size(), 1e300);
  for (int k = 0; k < kRepeats; ++k)
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const double t0 = cpu_now();
      jobs[j]();
      best[j] = std::min(best[j], cpu_now() - t0);
    }
  for (double& b : best) b /= count;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: conduction_cost SCENARIO [KEY=VALUE ...]\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each figure as it is measured
  const dem::Scenario scenario = dem::read_scenario(argv[1], std::vector<std::string>(argv + 2, argv + argc));
  const dem::ThermalStage* stage = nullptr;
  for (const dem::Stage& st : scenario.stages)
    if (!stage) stage = std::get_if<dem::ThermalStage>(&st);
  if (!stage) {
    std::fprintf(stderr, "conduction_cost: %s has no thermal stage\n", argv[1]);
    return 2;
  }
  // Three engines of the sample: one in the uniform mode, one under a temperature field, one
  // coupled to the conduction.
  dem::Engine uniform_engine = dem::engine_from_scenario(scenario, 1).engine;
  dem::Engine engine = dem::engine_from_scenario(scenario, 1).engine;
  dem::Engine coupled_engine = dem::engine_from_scenario(scenario, 1).engine;
  const std::size_t N = engine.elements().size();
  const int n = 100;
  // Every figure per iterate(1) call, as the coupled loop below steps.
  const auto iterations = [&](dem::Engine& e) {
    for (int k = 0; k < n; ++k) e.iterate(1);
  };
  std::unique_ptr<dem::StaticSolver> solver;
  const double setup = best_of([&] { solver = std::make_unique<dem::StaticSolver>(engine, dem::default_linear_method()); }, 1);
  // A field 10 K below the bonding temperature at the faces, as a quench's early state.
  std::vector<double> field(N);
  const double T0 = engine.reference_temperature(), side = (engine.box_max() - engine.box_min()).x();
  for (std::size_t i = 0; i < N; ++i) {
    const dem::Vec3 u = (engine.elements().reference_position.get(i) - engine.box_min()) / side;
    const double edge = std::min({u.x(), 1 - u.x(), u.y(), 1 - u.y(), u.z(), 1 - u.z()});
    field[i] = T0 - 10.0 * std::max(0.0, 1 - 10 * edge);
  }
  engine.set_temperature_field(field);
  coupled_engine.set_temperature_field(field);
  const dem::ThermalSettings settings = dem::thermal_settings_at(*stage, 0.0);
  std::unique_ptr<dem::ThermalNetwork> net;
  const double build = best_of([&] { net = std::make_unique<dem::ThermalNetwork>(engine, settings); }, 1);
  dem::ThermalSettings explicit_settings = settings;
  explicit_settings.scheme = dem::ThermalScheme::explicit_euler;
  for (dem::FaceBoundary& face : explicit_settings.faces)
    if (face.kind == dem::FaceCondition::convection || face.kind == dem::FaceCondition::temperature) face.T_K = T0;
  const dem::ThermalNetwork explicit_net(engine, explicit_settings);
  const double dt_explicit = explicit_net.explicit_time_step();
  std::vector<double> T = field;
  const double explicit_step = best_of([&] { for (int k = 0; k < n; ++k) explicit_net.step(T, dt_explicit); }, n);
  // What follows the field's new values in the engine: the bonds' free lengths and its mean.
  const double derive = best_of([&] { for (int k = 0; k < n; ++k) engine.update_temperature_field([](std::vector<double>&) {}); }, n);
  // The uniform iteration, the one under the field and the coupled one, in turn.
  const std::vector<double> side_by_side = best_of_each({[&] { iterations(uniform_engine); }, [&] { iterations(engine); },
                                                         [&] {
                                                           for (int k = 0; k < n; ++k) {
                                                             coupled_engine.iterate(1);
                                                             explicit_net.step(coupled_engine, dt_explicit);
                                                           }
                                                         }},
                                                        n);
  const double uniform = side_by_side[0], with_field = side_by_side[1], coupled = side_by_side[2];
  std::printf("%zu elements, %zu bonds, 1 thread, CPU time, best of %d\n", N, engine.bonds().size(), kRepeats);
  std::printf("bonds broken while timed: uniform %zu, under a field %zu, coupled %zu\n", uniform_engine.broken_bonds(),
              engine.broken_bonds(), coupled_engine.broken_bonds());
  if (uniform_engine.broken_bonds() + engine.broken_bonds() + coupled_engine.broken_bonds() != 0) {
    std::fprintf(stderr, "conduction_cost: bonds broke while timed: the engines' mechanical work differs, so the "
                         "figures below do not isolate the conduction\n");
    return 1;
  }
  std::printf("mechanical iteration: uniform %.4g ms, under a field %.4g ms (%+.1f %%)\n", 1e3 * uniform,
              1e3 * with_field, 100 * (with_field / uniform - 1));
  std::printf("explicit thermal step (dt %.3g s) %.4g ms; the engine's free lengths and mean from the new field %.4g ms\n",
              dt_explicit, 1e3 * explicit_step, 1e3 * derive);
  std::printf("per iteration: an iteration + explicit step on the engine's field %.4g ms: conduction adds %.1f %% to the "
              "uniform iteration (%.1f %% to the one under the field)\n",
              1e3 * coupled, 100 * (coupled / uniform - 1), 100 * (coupled / with_field - 1));
  std::printf("network build %.4g s\n", build);
  engine.set_temperature_field(field);
  const double implicit_step = best_of([&] { net->step(engine, stage->time_step_s); }, 1);
  const double solve = best_of([&] { solver->equilibrate(engine); }, 1);
  const double m = static_cast<double>(stage->iterations_per_step);
  std::printf("implicit thermal step on the engine's field (dt %.3g s): %.4g ms = %.2f mechanical iterations\n",
              stage->time_step_s, 1e3 * implicit_step, implicit_step / with_field);
  std::printf("static solver (%s) set-up %.4g s, equilibrium %.4g ms\n",
              dem::kLinearMethodNames[static_cast<int>(dem::default_linear_method())], setup, 1e3 * solve);
  const double stage_step = implicit_step + solve + m * with_field;
  const double mechanics = solve + m * uniform;
  std::printf("amortised: a step of the stage (implicit step, equilibrium, %zu iterations) %.4g ms; the conduction "
              "%.1f %% of it; the same equilibrium and uniform iterations %.4g ms: conduction and field add %.1f %%\n",
              stage->iterations_per_step, 1e3 * stage_step, 100 * implicit_step / stage_step, 1e3 * mechanics,
              100 * (stage_step / mechanics - 1));
  return 0;
}
