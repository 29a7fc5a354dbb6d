// The values of the FMU's output variables from a stepper's outputs, through the stepper's
// output table (libdem/stepper/stepper_outputs.hpp, which the Python module reads too): the
// FMU's get functions.
#pragma once

#include "fmu/variables.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <cstdint>
#include <optional>

namespace thermodem::fmu {

// One output's value: `real` for a Real variable, `integer` (unsaturated; FMI's Int32 saturates
// it) for an Integer one, as the table's `type` says.
struct OutputValue {
  Type type = Type::real;
  double real = 0;
  std::uint64_t integer = 0;
};

// The value of output variable `vr` (causality output in variables()); nullopt for any other
// value reference. Throws std::logic_error for an output variable that is not the stepper's.
std::optional<OutputValue> output_value(std::uint32_t vr, const dem::StepperOutputs& o);

}  // namespace thermodem::fmu
