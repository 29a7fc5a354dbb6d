#include "thermodem/checkpoints/checkpoint.hpp"

namespace dem {

Checkpoint make_checkpoint(const Engine& engine, const StepperState& stepper, std::string scenario_text,
                           std::string scenario_name) {
  Checkpoint c;
  c.code_version = THERMODEM_VERSION;
  c.scenario_text = std::move(scenario_text);
  c.scenario_name = std::move(scenario_name);
  c.engine = engine.state();
  c.stepper = stepper;
  return c;
}

}  // namespace dem
