// The conduction's cost against the mechanics' (docs/thermal.md, "Cost"); not run by CI.
//
//   conduction_cost SCENARIO [KEY=VALUE ...]
//
// On the scenario's engine, one thread, CPU time (CLOCK_PROCESS_CPUTIME_ID) of: a mechanical
// iteration in the uniform mode, the same under a temperature field (each bond's free length
// from its ends' mean temperature), the network's build, an explicit and an implicit thermal
// step (the scenario's first thermal stage's faces and time step), and the static equilibrium
// a `mechanics: static` thermal step solves (set-up and one solve). Each is the best of three.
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

// The best of three timings of `job`, divided by `count` [s].
double best_of_three(const std::function<void()>& job, double count) {
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double t0 = cpu_now();
    job();
    best = std::min(best, cpu_now() - t0);
  }
  return best / count;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: conduction_cost SCENARIO [KEY=VALUE ...]\n");
    return 2;
  }
  const dem::Scenario scenario = dem::read_scenario(argv[1], std::vector<std::string>(argv + 2, argv + argc));
  const dem::ThermalStage* stage = nullptr;
  for (const dem::Stage& st : scenario.stages)
    if (!stage) stage = std::get_if<dem::ThermalStage>(&st);
  if (!stage) {
    std::fprintf(stderr, "conduction_cost: %s has no thermal stage\n", argv[1]);
    return 2;
  }
  dem::Engine engine = dem::engine_from_scenario(scenario, 1).engine;
  const std::size_t N = engine.elements().size();
  const int n = 200;
  const double uniform = best_of_three([&] { engine.iterate(n); }, n);
  // A field 20 K below the bonding temperature at the faces, as a quench's early state.
  std::vector<double> field(N);
  const double T0 = engine.reference_temperature(), side = (engine.box_max() - engine.box_min()).x();
  for (std::size_t i = 0; i < N; ++i) {
    const dem::Vec3 u = (engine.elements().reference_position.get(i) - engine.box_min()) / side;
    const double edge = std::min({u.x(), 1 - u.x(), u.y(), 1 - u.y(), u.z(), 1 - u.z()});
    field[i] = T0 - 20.0 * std::max(0.0, 1 - 10 * edge);
  }
  engine.set_temperature_field(field);
  const double with_field = best_of_three([&] { engine.iterate(n); }, n);
  const dem::ThermalSettings settings = dem::thermal_settings_at(*stage, 0.0);
  std::unique_ptr<dem::ThermalNetwork> net;
  const double build = best_of_three([&] { net = std::make_unique<dem::ThermalNetwork>(engine, settings); }, 1);
  std::vector<double> T = field;
  const double dt_explicit = net->explicit_time_step();
  dem::ThermalSettings explicit_settings = settings;
  explicit_settings.scheme = dem::ThermalScheme::explicit_euler;
  const dem::ThermalNetwork explicit_net(engine, explicit_settings);
  const double explicit_step = best_of_three([&] { for (int k = 0; k < n; ++k) explicit_net.step(T, dt_explicit); }, n);
  const double implicit_step = best_of_three([&] { net->step(T, stage->time_step_s); }, 1);
  std::unique_ptr<dem::StaticSolver> solver;
  const double setup = best_of_three([&] { solver = std::make_unique<dem::StaticSolver>(engine); }, 1);
  const double solve = best_of_three([&] { solver->equilibrate(engine); }, 1);
  std::printf("%zu elements, %zu bonds, 1 thread, CPU time\n", N, engine.bonds().size());
  std::printf("mechanical iteration: uniform %.4g ms, under a field %.4g ms (%+.1f %%)\n", 1e3 * uniform,
              1e3 * with_field, 100 * (with_field / uniform - 1));
  std::printf("explicit thermal step (dt %.3g s): %.4g ms, %.1f %% of a mechanical iteration under the field\n",
              dt_explicit, 1e3 * explicit_step, 100 * explicit_step / with_field);
  std::printf("implicit thermal step (dt %.3g s): %.4g ms = %.2f mechanical iterations\n", stage->time_step_s,
              1e3 * implicit_step, implicit_step / with_field);
  std::printf("network build %.4g s; static solver set-up %.4g s, equilibrium %.4g s\n", build, setup, solve);
  const double stage_step = implicit_step + solve + static_cast<double>(stage->iterations_per_step) * with_field;
  std::printf("a thermal step of the stage (implicit step, static equilibrium, %zu iterations): %.4g ms, the "
              "conduction %.1f %% of it\n", stage->iterations_per_step, 1e3 * stage_step, 100 * implicit_step / stage_step);
  return 0;
}
