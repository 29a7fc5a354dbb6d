// Internal to the scenario reader: a schedule stage's body (`stages[].schedule`, or a schedule
// file's `schedule:` map), its points given inline or as a CSV file, and a ramp's rate control.
// The public face, read_schedule_file() and scenario_with_schedule(): scenario.hpp.
#pragma once

#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

#include <filesystem>
#include <vector>

namespace dem::scenario_detail {

// A ramp's rate control (section rate_control, core/temperature_ramp.hpp).
RampControl read_ramp_control(const Context& ctx, const Field& f);
// The body of a schedule stage; a relative `file:` is read from base_dir.
ScheduleStage read_schedule(const Context& ctx, const Field& body, const std::filesystem::path& base_dir);

}  // namespace dem::scenario_detail
