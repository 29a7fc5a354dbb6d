// Drives thermodem's stepper from a program of its own: a scenario's sample is built, cooled
// through the stepper in master steps, held for one more step (the stepper relaxes it there),
// and its strains are compared with the beams' free expansion alpha_mu * dT, which a
// single-phase sample follows once relaxed (uniformly scaled, every beam is at its free
// length), up to what its small face sets and the relaxation's tolerance leave (0.2 % on one
// axis at 400 elements). docs/embedding.md walks through it.
//
// Usage: free_expansion SCENARIO [KEY=VALUE ...]   (the overrides of `thermodem run --set`)
// Prints the stepper's outputs after each step as CSV, then the comparison.
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO [KEY=VALUE ...]\n", argv[0]);
    return 2;
  }
  try {
    const std::vector<std::string> overrides(argv + 2, argv + argc);
    const dem::Scenario scenario = dem::read_scenario(argv[1], overrides);
    dem::StepperSettings settings;  // 0.05 K per iteration; relaxes in a step that holds T
    dem::Stepper stepper = dem::stepper_from_scenario(scenario, settings, /*threads=*/1).stepper;
    const std::vector<dem::Material>& materials = stepper.engine().materials();

    const double T0 = stepper.outputs().T_K;
    const double cooling_K = 200.0;
    const int steps = 10;
    std::printf("time [s],T [K],eps_xx [1],eps_yy [1],eps_zz [1],sigma_xx [Pa],broken bonds,iteration\n");
    for (int k = 1; k <= steps + 1; ++k) {  // the last step holds the temperature: a dwell
      const double T = T0 - cooling_K * std::min(k, steps) / steps;
      stepper.set_temperature(T);
      stepper.advance(1.0);
      const dem::StepperOutputs o = stepper.outputs();
      std::printf("%.1f,%.6f,%.9e,%.9e,%.9e,%.6e,%llu,%llu\n", o.master_time_s, o.T_K, o.eps[0], o.eps[1], o.eps[2],
                  o.sigma_Pa[0], static_cast<unsigned long long>(o.broken_bonds),
                  static_cast<unsigned long long>(o.iteration));
    }

    const dem::StepperOutputs o = stepper.outputs();
    const double expected = materials[0].alpha_mu_per_K * (o.T_K - T0);
    double worst = 0;
    for (double e : o.eps) worst = std::max(worst, std::fabs(e - expected) / std::fabs(expected));
    std::printf("free expansion: %zu elements, %zu phase(s), alpha_mu * dT = %.9e, largest relative difference of "
                "eps_xx, eps_yy, eps_zz from it: %.3e\n",
                stepper.engine().elements().size(), materials.size(), expected, worst);
    return 0;
  } catch (const dem::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "free_expansion: %s\n", e.what());
    return 1;
  }
}
