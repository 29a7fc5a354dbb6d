#include "thermodem/scenario/failure_section.hpp"

#include "thermodem/core/number_text.hpp"

#include <cmath>

namespace dem::scenario_detail {

void read_failure_section(const Context& ctx, const Map& root, Scenario& s) {
  const auto x = root.optional("failure");
  if (!x) return;
  const Map f(ctx, *x, "failure", /*null_is_empty=*/true);
  if (auto y = f.optional("rule")) s.failure_rule = static_cast<FailureRule>(f.choice(*y));  // kFailureRuleNames
  if (s.failure_rule != FailureRule::softening) return;
  const auto check = [&](const Material& m, const char* phase) {
    if (std::isfinite(m.sigma_f_mu_Pa) && !(m.fracture_energy_J_per_m2 > 0))
      fail(ctx, x->node,
           std::string("failure.rule: softening needs materials.") + phase +
               ".fracture_energy_J_per_m2 (a number > 0, J/m^2): that phase can break (sigma_f_mu_Pa " +
               shortest_text(m.sigma_f_mu_Pa) + ")");
  };
  check(s.matrix, "matrix");
  if (s.inclusion) check(*s.inclusion, "inclusion");
}

}  // namespace dem::scenario_detail
