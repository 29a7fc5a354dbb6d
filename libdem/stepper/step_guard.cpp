#include "thermodem/stepper/step_guard.hpp"

#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/number_text.hpp"

#include <algorithm>
#include <cmath>

namespace dem {
namespace {

std::uint64_t ring_down(const Engine& engine) {
  const BondStore& b = engine.bonds();
  const ElementStore& el = engine.elements();
  double stiffness = 0, mass = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondConstants c = bond_constants(el, b, k);
    stiffness += c.k_axial * c.l0 * c.l0;
  }
  for (std::size_t e = 0; e < el.size(); ++e) mass += el.mass[e];
  const double dt = engine.time_step();
  if (!(stiffness > 0 && mass > 0 && dt > 0)) return 0;
  const double side = (engine.box_max() - engine.box_min()).maxCoeff();
  const double crossing = side / std::sqrt(stiffness / mass);  // [s]
  return static_cast<std::uint64_t>(std::ceil(kRingDownCrossings * crossing / dt));
}

const StepperSettingSpec& setting(const char* key) { return *find_stepper_setting(key); }

}  // namespace

StepGuard::StepGuard(const Engine& engine, const GuardSettings& g, SettingName name, std::string rate_control)
    : name_(std::move(name)), rate_control_(std::move(rate_control)) {
  restart(engine, g);
}

void StepGuard::restart(const Engine& engine, const GuardSettings& g) {
  g_ = g;
  ring_down_ = ring_down(engine);
  quiet_ = false;
}

namespace {
// Which check of a ramp n whole increments long is due: none before the ring-down, then one
// each check interval.
std::int64_t check_number(std::uint64_t n, std::uint64_t ring_down, std::uint64_t interval) {
  return n < ring_down ? -1 : static_cast<std::int64_t>((n - ring_down) / std::max<std::uint64_t>(interval, 1));
}
}  // namespace

void StepGuard::check_cracking(const Stepper& stepper, std::vector<GuardWarning>& out) {
  const StepperState& st = stepper.state();
  if (!st.cracked || st.kinetic_ratio.n == 0 || st.cracking_iterations < ring_down_ ||
      warned_.count("cracking_kinetic_ratio"))
    return;
  StageEnd end;
  end.path = "the stepper's ramps to master time " + shortest_text(st.master_time_s) + " s (iteration " +
             std::to_string(stepper.engine().iteration()) + ", " + std::to_string(st.cracking_iterations) +
             " ramp iterations since its first break)";
  end.fix = "lower " + name_(setting("max_dT_per_iteration_K"));
  end.rate_control = rate_control_;
  if (auto w = cracking_warning(g_, end, st.kinetic_ratio.mean())) {
    warned_.insert(w->quantity);
    out.push_back(std::move(*w));
  }
}

std::vector<GuardWarning> StepGuard::after_advance(const Stepper& stepper) {
  std::vector<GuardWarning> out;
  check_cracking(stepper, out);
  const AdvanceReport& a = stepper.last_advance();
  const Engine& engine = stepper.engine();
  const StepperState& st = stepper.state();
  // The ramp under way and how far it has gone are the stepper's state (restored with it), so a
  // restored or resumed run is checked where the uninterrupted one is.
  const std::uint64_t n = st.ramp_increments;
  const bool ramp_due = st.ramp_direction != 0 && a.ramp_iterations > 0 &&
                        check_number(n, ring_down_, check_interval()) >
                            check_number(a.ramp_increments_before, ring_down_, check_interval());
  quiet_ = a.relaxed || ramp_due;
  if (!quiet_) return out;
  // Against the load the ramp came from, too: a ramp back toward T0 unloads the sample.
  last_ = vibration(engine, st.ramp_direction != 0 ? st.ramp_anchor_K - engine.reference_temperature() : 0.0);
  const double T = engine.temperature();

  StageEnd end;
  end.path = "the step to master time " + shortest_text(stepper.state().master_time_s) + " s (iteration " +
             std::to_string(engine.iteration()) + ", T = " + shortest_text(T) + " K" +
             (a.relaxed ? ", relaxed" : ", " + std::to_string(n) + " iterations into its ramp") +
             ")";
  end.relaxed = a.relaxed;
  end.fix = a.relaxed ? "lower " + name_(setting("relax_sigma_tolerance_Pa")) + " and " +
                            name_(setting("relax_eps_tolerance"))
                      : "lower " + name_(setting("max_dT_per_iteration_K"));
  for (GuardWarning& w : stage_end_warnings(engine, g_, end, last_))
    if (warned_.insert(w.quantity).second) out.push_back(std::move(w));
  return out;
}

}  // namespace dem
