#include "thermodem/stepper/stepper_settings.hpp"

#include "thermodem/core/number_text.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace dem {
namespace {

constexpr double kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string unit_suffix(const StepperSettingSpec& spec) {
  return std::strcmp(spec.unit, "1") == 0 ? "" : std::string(" ") + spec.unit;
}

}  // namespace

const std::array<StepperSettingSpec, kStepperSettingCount>& stepper_setting_specs() {
  static const std::array<StepperSettingSpec, kStepperSettingCount> specs = {{
      {"max_dT_per_iteration_K", "max_dT_per_iteration", "K", 0, true, kInf, &StepperSettings::max_dT_per_iteration_K,
       nullptr, "the ramp's largest temperature step per iteration"},
      {"relax_sigma_tolerance_Pa", "relax_sigma_tolerance", "Pa", 0, true, kInf,
       &StepperSettings::relax_sigma_tolerance_Pa, nullptr,
       "relaxed when sigma changes per iteration by no more than this (30 iterations in a row)"},
      {"relax_eps_tolerance", "relax_eps_tolerance", "1", 0, true, kInf, &StepperSettings::relax_eps_tolerance,
       nullptr, "relaxed when eps changes per iteration by no more than this (30 iterations in a row)"},
      {"relax_max_iterations", "relax_max_iterations", "1", 0, false, kInt32Max, nullptr,
       &StepperSettings::relax_max_iterations, "the most relaxation iterations per advance"},
  }};
  return specs;
}

const StepperSettingSpec* find_stepper_setting(const std::string& name) {
  for (const StepperSettingSpec& spec : stepper_setting_specs())
    if (name == spec.key || name == spec.fmu_name) return &spec;
  return nullptr;
}

double value_of(const StepperSettings& s, const StepperSettingSpec& spec) {
  return spec.real ? s.*spec.real : static_cast<double>(s.*spec.count);
}

void assign(StepperSettings& s, const StepperSettingSpec& spec, double value) {
  if (spec.real)
    s.*spec.real = value;
  else
    s.*spec.count = static_cast<std::uint64_t>(value);
}

std::string default_text(const StepperSettingSpec& spec) { return shortest_text(value_of(StepperSettings{}, spec)); }

double least_allowed(const StepperSettingSpec& spec) {
  if (!spec.lower_open) return spec.lower;
  return spec.lower == 0 ? std::numeric_limits<double>::min() : std::nextafter(spec.lower, HUGE_VAL);
}

std::string range_text(const StepperSettingSpec& spec) {
  std::string t = (spec.lower_open ? "> " : ">= ") + shortest_text(spec.lower);
  if (std::isfinite(spec.upper)) t += " and <= " + shortest_text(spec.upper);
  return t;
}

std::string range_error(const StepperSettingSpec& spec, double value) {
  if (!std::isfinite(value)) return "must be finite, got " + shortest_text(value);
  if (spec.count && value != std::floor(value)) return "must be a whole number, got " + shortest_text(value);
  const bool below = spec.lower_open ? !(value > spec.lower) : !(value >= spec.lower);
  if (below || value > spec.upper) return "must be " + range_text(spec) + unit_suffix(spec) + ", got " + shortest_text(value);
  return "";
}

}  // namespace dem
