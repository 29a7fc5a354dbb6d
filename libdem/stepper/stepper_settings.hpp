// The stepper's numeric settings, each described once: the scenario's key (a schedule stage's)
// and the Python keyword, the FMU's parameter, the unit, the default (StepperSettings') and the
// range. The stepper's validate(), the scenario reader's key table, the FMU's variable table
// (start, min and max in modelDescription.xml) and its set functions all take theirs from here.
#pragma once

#include "thermodem/stepper/stepper_state.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace dem {

struct StepperSettingSpec {
  const char* key;       // scenario key (stages[].schedule) and Python keyword, the unit in the name
  const char* fmu_name;  // the FMU's parameter (its unit declared beside it)
  const char* unit;      // "K", "Pa", "1"
  // Allowed: finite, > lower (lower_open) or >= lower, and <= upper. A count's upper bound is
  // the FMI Integer's (int32).
  double lower;
  bool lower_open;
  double upper;
  double StepperSettings::*real;          // the field of a real setting, else null
  std::uint64_t StepperSettings::*count;  // the field of a count, else null
  const char* meaning;
};

inline constexpr std::size_t kStepperSettingCount = 4;
const std::array<StepperSettingSpec, kStepperSettingCount>& stepper_setting_specs();
// The spec of a scenario key or FMU parameter name; null for another name.
const StepperSettingSpec* find_stepper_setting(const std::string& key_or_fmu_name);

double value_of(const StepperSettings& s, const StepperSettingSpec& spec);
// Sets the field (a count from a whole value); no range check (range_error).
void assign(StepperSettings& s, const StepperSettingSpec& spec, double value);
// The default, as the scenario's key table and modelDescription.xml write it ("0.05", "5000").
std::string default_text(const StepperSettingSpec& spec);
// The least value allowed that a text reader takes: the lower bound, or above an open one the
// next double (above 0 the least normal double, DBL_MIN: the readers refuse subnormal numbers).
// modelDescription.xml's min (FMI's min is inclusive) and the tests' "just inside".
double least_allowed(const StepperSettingSpec& spec);
// The range in words ("> 0", ">= 0 and <= 2147483647").
std::string range_text(const StepperSettingSpec& spec);
// Empty when `value` is allowed, else why not, with the unit: "must be > 0 Pa, got -1",
// "must be finite, got inf", "must be a whole number, got 2.5".
std::string range_error(const StepperSettingSpec& spec, double value);

}  // namespace dem
