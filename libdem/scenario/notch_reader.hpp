// Internal to the scenario reader: `sample.notch` (builder/notch.hpp).
#pragma once

#include "thermodem/builder/notch.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

#include <optional>

namespace dem::scenario_detail {

// The notch's keys; with the box of a built sample (`box`: its side), checked against it too
// (check_notch()), each error naming its key.
NotchSpec read_notch(const Context& ctx, const Field& f, std::optional<double> box_side_m);

}  // namespace dem::scenario_detail
