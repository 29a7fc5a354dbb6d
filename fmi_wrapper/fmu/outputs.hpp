// The values of the FMU's output variables from a stepper's outputs: the one mapping from
// dem::StepperOutputs onto the variable table's outputs, used by the FMU's get functions and by
// the Python module's Stepper.outputs() (so both give the same names, units and values).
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
// value reference. Throws std::logic_error for an output of the table it has no value for.
std::optional<OutputValue> output_value(std::uint32_t vr, const dem::StepperOutputs& o);

}  // namespace thermodem::fmu
