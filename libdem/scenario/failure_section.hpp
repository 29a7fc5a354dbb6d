// The scenario's `failure:` section (internal to libdem/scenario): which failure rule the engine
// applies (failure/failure_rule.hpp), that rule's own keys and the material values it needs.
#pragma once

#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

#include <optional>

namespace dem::scenario_detail {

// Reads `failure.rule` of the root map into s.failure_rule and the keys of the rule chosen (the
// nonlocal rule: `nonlocal_radius_m`, required with it, refused with another), and checks, once
// the materials are read, that each phase the rule lets break has the values it needs (the
// softening rule: a `fracture_energy_J_per_m2`). Throws ScenarioError naming the key.
void read_failure_section(const Context& ctx, const Map& root, Scenario& s);

// The failure rule a material file's sigma_f_mu_Pa is calibrated under, from the file's document
// `root`: its `calibration.failure_rule`, the paper's where the record names none (the rule
// calibrate used before it recorded one); none for a file without a `calibration:` map. Throws
// ScenarioError naming the file (ctx) and the key for a value that is not a rule.
std::optional<FailureRule> calibrated_failure_rule(const Context& ctx, const YAML::Node& root);

}  // namespace dem::scenario_detail
