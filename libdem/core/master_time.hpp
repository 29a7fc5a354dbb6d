// Master time [s] (the co-simulation's, a schedule's) is a sum of steps, so a time meant to
// equal another differs from it by round-off. The one tolerance every front end compares
// master times with: 1e-9 of the largest of the step, the times compared and 1 s.
#pragma once

#include <algorithm>
#include <cmath>

namespace dem {

inline double master_time_tolerance(double step_s, double t_s) {
  return 1e-9 * std::max({1.0, std::fabs(t_s), std::fabs(step_s)});
}

// Whether master times a and b are the same, steps of step_s apart at most.
inline bool same_master_time(double a, double b, double step_s) {
  return std::fabs(a - b) <= master_time_tolerance(step_s, std::max(std::fabs(a), std::fabs(b)));
}

// The master time after a step of step_s from t toward `end`: t + step_s, or `end` when that
// reaches it or falls short of it by no more than the tolerance (the last step lands on it).
inline double next_master_time(double t, double step_s, double end) {
  const double n = t + step_s;
  return n >= end || same_master_time(n, end, step_s) ? end : n;
}

}  // namespace dem
