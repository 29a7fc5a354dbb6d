#include "thermodem/scenario/stepper_reader.hpp"

#include "thermodem/core/types.hpp"
#include "thermodem/thermal/conduction.hpp"

#include <iterator>
#include <string>
#include <vector>

namespace dem::scenario_detail {

ThermalStepping read_stepper_section(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "stepper", /*null_is_empty=*/true);
  ThermalStepping th;
  const auto x = m.optional("thermal");
  if (!x) return th;
  const Map t(ctx, *x, "stepper.thermal", false);
  th.on = true;
  th.time_step_s = t.number(t.required("time_step_s"));
  if (auto y = t.optional("scheme")) th.scheme = static_cast<std::uint8_t>(t.choice(*y));  // kThermalSchemeNames
  if (auto y = t.optional("iterations_per_step")) th.iterations_per_step = static_cast<std::uint64_t>(t.integer(*y));
  if (auto y = t.optional("broken_conductance_fraction")) th.broken_conductance_fraction = t.number(*y);
  if (auto y = t.optional("initial_T_K")) th.initial_T_K = t.number(*y);
  if (auto y = t.optional("faces")) {
    if (!y->node.IsSequence() || y->node.size() == 0)
      fail(ctx, y->node, y->path + " must be a list of face names (x_minus ... z_plus), got " + describe(y->node));
    const std::vector<std::string> names(std::begin(kFaceNames), std::end(kFaceNames));
    th.faces = 0;
    for (std::size_t k = 0; k < y->node.size(); ++k)
      th.faces |= static_cast<std::uint8_t>(
          1u << read_choice(ctx, Field{y->node[k], y->path + "[" + std::to_string(k) + "]"}, names));
  }
  return th;
}

}  // namespace dem::scenario_detail
