// The scenario `thermodem run` and Python's run() and Stepper() run when given a file or none.
#include "default_scenario.hpp"
#include "driver/run.hpp"
#include "thermodem/scenario/overrides.hpp"

namespace thermodem {

dem::Scenario scenario_to_run(const std::string& file, const std::vector<std::string>& sets) {
  return file.empty() ? dem::parse_scenario(dem::apply_overrides(kDefaultScenario, sets, kDefaultScenarioName),
                                            kDefaultScenarioName, ".", sets)
                      : dem::read_scenario(file, sets);
}

std::filesystem::path default_out_dir(const dem::Scenario& scenario) {
  return std::filesystem::path("out") / scenario.name;
}

}  // namespace thermodem
