#include "thermodem/scenario/failure_section.hpp"

namespace dem::scenario_detail {

namespace {

// The nonlocal rule's keys (failure/nonlocal_stress.hpp).
void read_nonlocal_keys(const Context& ctx, const Map& f, Scenario& s) {
  const auto radius = f.optional("nonlocal_radius_m");
  if (s.failure_rule != FailureRule::nonlocal) {
    if (radius) fail(ctx, radius->node, "failure.nonlocal_radius_m is read only with `failure.rule: nonlocal`");
    return;
  }
  if (!radius)
    fail(ctx, f.field().node, "failure.nonlocal_radius_m is required with `failure.rule: nonlocal` (a number > 0, m)");
  s.nonlocal_radius_m = f.number(*radius);
}

}  // namespace

void read_failure_section(const Context& ctx, const Map& root, Scenario& s) {
  const auto x = root.optional("failure");
  if (!x) return;
  const Map f(ctx, *x, "failure", /*null_is_empty=*/true);
  if (auto y = f.optional("rule")) s.failure_rule = static_cast<FailureRule>(f.choice(*y));  // kFailureRuleNames
  read_nonlocal_keys(ctx, f, s);
}

}  // namespace dem::scenario_detail
