// The quasi-static guard of a stepped run: the FMU, Python's Stepper and a schedule stage of
// `thermodem run` check, after every advance of their Stepper, that what the master reads is
// not read off a vibrating sample (docs/reliability.md, "Physics guards").
//
// A master steps a cooling mid-ramp, where the stage-end measure (probes/vibration.hpp: the
// vibration against the elastic energy) does not apply at every step: when a ramp starts
// (from rest, after a hold that relaxed, at a reversal) the sample has not yet taken up the
// ramp's strain field, and the ratio is large in any run (on the default's
// 2,000-element sample stepped at 0.05 K per iteration, damped: 0.04-0.09 over the first 100
// iterations, 0.44 at iteration 150, 7.5e-3 by iteration 1,000). So the guard measures at
// quiet points:
//  - the end of a relaxation that reached its criterion (relaxation `hold` or `every_step`);
//  - a step of a ramp ring_down_iterations() or more increments long (StepperState::
//    ramp_increments: a ramp starts afresh after a hold and at a reversal), by when a damped
//    sample's start transient has died away, and what vibration is left is what the bonds'
//    breaks put in and the damping did not take out (an undamped sample keeps it: the trap of a
//    scenario with integrator.local_damping 0); then once each check_interval() increments.
//    A controlled ramp (rate_control) has no increments count: it is checked where it relaxes.
// Where it checks follows from the stepper's state, so a restored or resumed run is checked
// where the uninterrupted one is.
// There it applies stage_end_warnings() (vibration against elastic energy; after a relaxation
// also the residual force), with guards.kinetic_strain_ratio and guards.residual_force_ratio.
// Apart from the quiet points, after every advance once the ramps since the stepper's first break
// have run ring_down_iterations() iterations: the mean K / U over them (StepperState::
// kinetic_ratio, sampled as a dilatometry samples it) against guards.cracking_kinetic_ratio, the
// dilatometry's measure and threshold (probes/guards.hpp's cracking_warning). The dilatometry
// judges its mean once, at its end; a stepper has no end, so the mean so far is judged, after a
// ring-down's worth of ramp so that the first break's burst alone does not decide it.
// Each quantity warns once per guard (a master stepping a cooling hears of it once, not at
// every step). The guard reads the state only: a guarded advance gives the bits of an unguarded one.
#pragma once

#include "thermodem/probes/guards.hpp"
#include "thermodem/probes/vibration.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace dem {

// A ramp's start transient has died away after this many times the time a wave takes to cross
// the sample's longest side (ring_down_iterations()).
inline constexpr double kRingDownCrossings = 20;

class StepGuard {
 public:
  // How a front end spells a stepper setting in a message ("max_dT_per_iteration_K", "the
  // parameter max_dT_per_iteration", "stages[0].schedule.max_dT_per_iteration_K").
  using SettingName = std::function<std::string(const StepperSettingSpec&)>;

  // `rate_control`: how the front end names the stepper's rate control, for the cracking
  // warning's remedy ("stages[0].schedule.rate_control"; empty: it has none to set).
  StepGuard(const Engine& engine, const GuardSettings& g, SettingName name, std::string rate_control = {});
  // A state restored or replaced under the guard, with the thresholds of its scenario (its
  // sample's ring-down measured again); the quantities warned of stay warned.
  void restart(const Engine& engine, const GuardSettings& g);
  // After an advance of `stepper`: the warnings of quantities not warned of before.
  std::vector<GuardWarning> after_advance(const Stepper& stepper);

  // kRingDownCrossings times L / (c dt): L the box's longest side, c = sqrt(sum_b k_axial l0^2 /
  // sum_e m), the speed of a wave through the bond network, which for an affine strain stores
  // sum_b k_axial l0^2 eps^2 / 2 (an upper estimate of the longitudinal wave speed, so the
  // crossing time is, if anything, short).
  std::uint64_t ring_down_iterations() const { return ring_down_; }
  // A ramp is measured once per this many increments after its ring-down (a quarter of it:
  // the measure costs about an iteration, a pass over the bonds).
  std::uint64_t check_interval() const { return ring_down_ / 4; }
  // The measure at the last quiet point measured (none yet: ratio 0), and whether the last
  // advance ended at a quiet point.
  const Vibration& last_vibration() const { return last_; }
  bool last_quiet() const { return quiet_; }

 private:
  // The cracking warning, once the ramps since the first break span the ring-down.
  void check_cracking(const Stepper& stepper, std::vector<GuardWarning>& out);
  GuardSettings g_;
  SettingName name_;
  std::string rate_control_;
  std::uint64_t ring_down_ = 0;
  bool quiet_ = false;
  Vibration last_;
  std::set<std::string> warned_;
};

}  // namespace dem
