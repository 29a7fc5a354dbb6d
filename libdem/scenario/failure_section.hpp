// The scenario's `failure:` section (internal to libdem/scenario): which failure rule the engine
// applies (failure/failure_rule.hpp), that rule's own keys and the material values it needs.
#pragma once

#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

namespace dem::scenario_detail {

// Reads `failure.rule` of the root map into s.failure_rule and the keys of the rule chosen (the
// nonlocal rule: `nonlocal_radius_m`, required with it, refused with another), and checks, once
// the materials are read, that each phase the rule lets break has the values it needs (the
// softening rule: a `fracture_energy_J_per_m2`). Throws ScenarioError naming the key.
void read_failure_section(const Context& ctx, const Map& root, Scenario& s);

}  // namespace dem::scenario_detail
