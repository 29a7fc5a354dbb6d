// Internal to the scenario reader: the `stepper` section (stepper/stepper_state.hpp's
// ThermalStepping: the mode of the FMU's and Python's stepper).
#pragma once

#include "thermodem/scenario/yaml_fields.hpp"
#include "thermodem/stepper/stepper_state.hpp"

namespace dem::scenario_detail {

// `stepper.thermal`, each error naming its key; without it, the uniform mode (on = false).
ThermalStepping read_stepper_section(const Context& ctx, const Field& f);

}  // namespace dem::scenario_detail
