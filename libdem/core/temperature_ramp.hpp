// The temperature ramp of the dilatometry stage and of the Stepper (DESIGN §2): one function,
// so that a ramp cut into master steps of any size lands on the direct ramp's temperatures.
#pragma once

#include <cstdint>

namespace dem {

// A target within this many increments of a whole increment is that increment: round-off
// in a master's schedule (T(t) interpolated from a table) does not add a sliver of an
// iteration, and the sample lands on the direct ramp's grid.
inline constexpr double kRampSnap = 1e-6;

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

}  // namespace dem
