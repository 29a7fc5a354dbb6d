// The stepper's outputs as one table: each output's name, unit, kind (a real or a count),
// whether it changes only at events, what it means and how its value is read from
// StepperOutputs. The FMU's output variables (fmi_wrapper/fmu/variables.cpp) and the Python
// module's Stepper.outputs() and output_variables() are generated from it, so a new output is
// added here once and appears in both.
#pragma once

#include "thermodem/stepper/stepper_state.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace dem {

enum class OutputKind : std::uint8_t { real, count };  // FMI Real/Float64, Integer/Int32 (saturated)

struct StepperOutputSpec {
  const char* name;     // the FMU's variable, Python's outputs() key
  const char* unit;     // "Pa", "1", "1/m", "K"; "" for a count
  OutputKind kind;
  bool discrete;        // changes only at events (a count), else continuously
  const char* meaning;  // the FMU's description
  double (*real)(const StepperOutputs&);          // the value of a real output, else null
  std::uint64_t (*count)(const StepperOutputs&);  // the value of a count, else null
};

inline constexpr std::size_t kStepperOutputCount = 19;
const std::array<StepperOutputSpec, kStepperOutputCount>& stepper_output_specs();
// The spec of an output name; null for another name.
const StepperOutputSpec* find_stepper_output(const std::string& name);
// "Real" or "Integer": the kind as FMI 2 names its type (Python's output_variables()).
const char* output_kind_name(OutputKind kind);

}  // namespace dem
