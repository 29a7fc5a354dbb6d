#include "thermodem/scenario/failure_section.hpp"

#include "thermodem/core/number_text.hpp"

#include <cmath>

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

// The softening rule needs a fracture energy in every phase that can break.
void check_softening_materials(const Context& ctx, const YAML::Node& section, const Scenario& s) {
  if (s.failure_rule != FailureRule::softening) return;
  const auto check = [&](const Material& m, const char* phase) {
    if (std::isfinite(m.sigma_f_mu_Pa) && !(m.fracture_energy_J_per_m2 > 0))
      fail(ctx, section,
           std::string("failure.rule: softening needs materials.") + phase +
               ".fracture_energy_J_per_m2 (a number > 0, J/m^2): that phase can break (sigma_f_mu_Pa " +
               shortest_text(m.sigma_f_mu_Pa) + ")");
  };
  check(s.matrix, "matrix");
  if (s.inclusion) check(*s.inclusion, "inclusion");
}

}  // namespace

void read_failure_section(const Context& ctx, const Map& root, Scenario& s) {
  const auto x = root.optional("failure");
  if (!x) return;
  const Map f(ctx, *x, "failure", /*null_is_empty=*/true);
  if (auto y = f.optional("rule")) s.failure_rule = static_cast<FailureRule>(f.choice(*y));  // kFailureRuleNames
  read_nonlocal_keys(ctx, f, s);
  check_softening_materials(ctx, x->node, s);
}

}  // namespace dem::scenario_detail
