// The temperature ramp of the dilatometry stage and of the Stepper (DESIGN §2): one function,
// so that a ramp cut into master steps of any size lands on the direct ramp's temperatures.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dem {

// A target within this many increments of a whole increment is that increment: round-off
// in a master's schedule (T(t) interpolated from a table) does not add a sliver of an
// iteration, and the sample lands on the direct ramp's grid.
inline constexpr double kRampSnap = 1e-6;

// The default ramp rate of a cooling stage and of the Stepper: the paper's 1/20 K per
// iteration (section 4.6.1, Figure 9).
inline constexpr double kDefaultRamp_K_per_iteration = 0.05;

struct RampIncrement {
  double T_K = 0;     // temperature of the increment's iteration [K]
  bool last = false;  // the ramp reaches its target with this increment
  bool whole = true;  // a whole increment (on the grid), not the partial one that ends on the target
};

// Increment k >= 1 of the ramp from `anchor_K` toward `target_K` (!= anchor_K) at `dT_K` > 0
// per iteration: anchor ± k dT_K, computed from k so that no rounding accumulates and every
// cut of the ramp gives the same temperatures. The increment within kRampSnap dT_K of the
// target ends the ramp on its grid temperature; one that would pass the target is the target
// itself (a partial increment) and ends the ramp.
inline RampIncrement ramp_increment(double anchor_K, double target_K, double dT_K, std::uint64_t k) {
  const double direction = target_K > anchor_K ? 1.0 : -1.0;
  const double T = anchor_K + direction * (static_cast<double>(k) * dT_K);
  const double beyond = direction * (T - target_K);  // > 0: past the target
  if (beyond > kRampSnap * dT_K) return {target_K, true, false};
  return {T, beyond >= -kRampSnap * dT_K, true};
}

// ---- rate control ----
// A controlled ramp adapts its increment to the kinetic energy K of the sample against the
// elastic energy U its bonds store: the largest increment while no bond has broken (an
// undamaged state does not depend on the rate: halving the rates moves it by < 0.25 %,
// docs/paper-reproduction.md)
// or K <= kinetic_ratio U, slower when cracking turns stored energy into motion, down to
// min_fraction of the largest. The increment depends on the state only (broken bonds, K, U),
// so a resumed ramp takes the same increments.
struct RampControl {
  double kinetic_ratio = 0;     // the K/U above which the ramp slows; 0: off (fixed increments)
  double min_fraction = 0.0625; // the slowest increment over the largest, in (0, 1]
  bool on() const { return kinetic_ratio > 0; }
};

// U is evaluated (a pass over the bonds) every this many iterations of the engine, and at a
// ramp's start; K (a pass over the elements) every iteration.
inline constexpr std::uint64_t kRampEnergyEvery = 20;

// K / U, the kinetic energy over the bonds' elastic energy, over a ramp after its first break:
// the measure of guards.cracking_kinetic_ratio (probes/guards.hpp), kept by a dilatometry
// (StageState) and a Stepper (StepperState) alike. A fixed ramp samples it after every
// kRampEnergyEvery-th iteration of the engine, a controlled one before every iteration (with the
// U it steers by). The sum is the exact double accumulated in sampling order, never recomputed.
struct KineticRatioStats {
  double peak = 0, sum = 0;
  std::uint64_t n = 0;
  // Adds the sample K / U (0 for U <= 0).
  void add(double kinetic_J, double elastic_J) {
    const double ratio = elastic_J > 0 ? kinetic_J / elastic_J : 0.0;
    peak = std::max(peak, ratio);
    sum += ratio;
    ++n;
  }
  double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
};

// The increment of a controlled ramp: dT_max while K <= r U (r = kinetic_ratio), else
// dT_max sqrt(r U / K), at least min_fraction dT_max. In a steady ramp K grows as the rate
// squared, so the square root brings K / U back to r in one step of the rate.
inline double controlled_increment(double dT_max_K, const RampControl& c, double kinetic_J, double elastic_J) {
  if (!(kinetic_J > c.kinetic_ratio * elastic_J)) return dT_max_K;
  return dT_max_K * std::max(std::sqrt(c.kinetic_ratio * elastic_J / kinetic_J), c.min_fraction);
}

// One increment of dT_K > 0 from T_K toward target_K (!= T_K): T_K +- dT_K, or the target
// itself (last) when that reaches it, passes it or lands within kRampSnap dT_K of it. The
// temperatures accumulate, so a controlled ramp is not on the fixed ramp's grid.
inline RampIncrement ramp_step(double T_K, double target_K, double dT_K) {
  const double direction = target_K > T_K ? 1.0 : -1.0;
  const double next = T_K + direction * dT_K;
  if (direction * (next - target_K) >= -kRampSnap * dT_K) return {target_K, true, false};
  return {next, false, true};
}

}  // namespace dem
