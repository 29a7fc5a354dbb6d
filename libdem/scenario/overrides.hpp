// Command-line overrides of scenario values: "sample.build.elements=2000",
// "stages[1].tensile.max_strain=1e-4". Applied to the YAML text before validation, so an
// overridden value is checked like any other and the run records the text it used. The sections
// a key path names that the text lacks are created (`integrator.local_damping=0.3` without an
// `integrator:` map), so a misspelt section is refused by the reader by its name.
#pragma once

#include "thermodem/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace dem {

// Returns the YAML text with each KEY=VALUE assignment applied (VALUE parsed as YAML).
// Throws ScenarioError naming `origin` and the assignment for a malformed one.
std::string apply_overrides(const std::string& yaml_text, const std::vector<std::string>& assignments,
                            const std::string& origin);

}  // namespace dem
