// The scenario's `failure:` section (internal to libdem/scenario): which failure rule the engine
// applies (failure/failure_rule.hpp), and that rule's own keys.
#pragma once

#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

namespace dem::scenario_detail {

// Reads `failure.rule` of the root map into s.failure_rule, and the keys of the rule chosen (the
// nonlocal rule: `nonlocal_radius_m`, required with it, refused with another). Throws
// ScenarioError naming the key.
void read_failure_section(const Context& ctx, const Map& root, Scenario& s);

}  // namespace dem::scenario_detail
