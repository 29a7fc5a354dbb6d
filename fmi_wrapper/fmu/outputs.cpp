#include "fmu/outputs.hpp"

#include "thermodem/stepper/stepper_outputs.hpp"

#include <stdexcept>
#include <string>

namespace thermodem::fmu {

std::optional<OutputValue> output_value(std::uint32_t r, const dem::StepperOutputs& o) {
  const Variable* v = find_variable(r);
  if (!v || v->causality != Causality::output) return std::nullopt;
  const dem::StepperOutputSpec* spec = dem::find_stepper_output(v->name);
  if (!spec) throw std::logic_error(std::string("output variable ") + v->name + " is not an output of the stepper");
  OutputValue out;
  out.type = v->type;  // the table's type says which field holds the value
  if (spec->count)
    out.integer = spec->count(o);
  else
    out.real = spec->real(o);
  return out;
}

}  // namespace thermodem::fmu
