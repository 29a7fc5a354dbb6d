// Internal to the scenario reader: `stages[].thermal` (virtual_tests/stages.hpp's ThermalStage).
#pragma once

#include "thermodem/scenario/yaml_fields.hpp"
#include "thermodem/virtual_tests/stages.hpp"

namespace dem::scenario_detail {

// The stage's keys and its faces' (`faces.all`, then each face's own), each error naming its key.
ThermalStage read_thermal_stage(const Context& ctx, const Field& f);

}  // namespace dem::scenario_detail
