// Parameters of the virtual tests a scenario chains (paper section 4.6.1 and 5.1).
#pragma once

#include "thermodem/core/master_time.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dem {

// How a dilatometry or tensile stage is solved: explicit damped dynamics (the paper's), or
// static equilibrium (libdem/static: the zero-rate limit of an elastic stage, one solve per
// point; a breakable cooling is solved statically up to just before its first break and
// explicitly from there).
enum class StageSolver : std::uint8_t { explicit_dynamics = 0, static_equilibrium = 1 };
inline constexpr const char* kStageSolverNames[] = {"explicit", "static"};  // by value, as in scenarios

// A linear regression of the thermal strain against temperature over [from_K, to_K] (in
// either order), reported under `key` in the summary (section 7: damaged and undamaged CTE).
struct AlphaFit {
  std::string key;
  double from_K = 0;
  double to_K = 0;
};

// Virtual dilatometry (eq. 21-23), or a cooling: ramp T by delta_T_K at dT_per_iteration_K,
// then relax; optional regressions of the strain-temperature curve.
struct DilatometryStage {
  double delta_T_K = 500;
  double dT_per_iteration_K = 0.05;
  std::size_t relax_iterations = 0;
  std::vector<AlphaFit> fits;
  StageSolver solver = StageSolver::explicit_dynamics;
  // Off by default: every increment dT_per_iteration_K. On: increments of at most
  // dT_per_iteration_K adapted to K / U (core/temperature_ramp.hpp); the fits then take one
  // point per dT_per_iteration_K of the ramp (the first iteration past each multiple), as
  // many as the fixed ramp's.
  RampControl control;
};

// Virtual tensile test (eq. 25-33): opposite imposed x-displacements of S_x+ and S_x-.
struct TensileStage {
  double displacement_per_iteration_m = 2e-11;  // imposed on each face, in opposite senses
  double max_strain = 2e-4;                     // stop when eps_xx reaches this
  std::size_t hold_iterations = 0;              // optional hold at max strain
  bool frozen = false;         // no bond breaks during the test (non-destructive, sigma_f = inf)
  double failure_drop = 0.2;   // failure: sigma_xx falls below (1 - failure_drop) of its peak
  bool stop_at_failure = true; // end the loading once failure is detected
  StageSolver solver = StageSolver::explicit_dynamics;
};

// A thermal schedule run through the Stepper (DESIGN §2): piecewise-linear T(t) [K] against
// master time t [s]; points strictly increasing in t (several cycles allowed). Master time
// advances by master_step_s (the last step shortened to land on the end); before each
// advance the input temperature is T at the end of that step.
struct SchedulePoint {
  double t_s = 0;
  double T_K = 0;
};
struct ScheduleStage {
  std::vector<SchedulePoint> points;   // at least two
  std::string file;                    // the CSV it was read from, if any (for messages)
  double master_step_s = 10;
  StepperSettings stepper;  // ramp and relaxation (boundary: free)

  double t_begin() const { return points.front().t_s; }
  double t_end() const { return points.back().t_s; }
  // T(t), linear between points, held constant outside [t_begin, t_end].
  double temperature_at(double t) const {
    if (t <= points.front().t_s) return points.front().T_K;
    for (std::size_t k = 1; k < points.size(); ++k)
      if (t <= points[k].t_s) {
        const SchedulePoint& a = points[k - 1];
        const SchedulePoint& b = points[k];
        return a.T_K + (b.T_K - a.T_K) * ((t - a.t_s) / (b.t_s - a.t_s));
      }
    return points.back().T_K;
  }
  // The master time after a step from t: t + master_step_s, or t_end when that reaches it
  // (core/master_time.hpp's tolerance).
  double next_time(double t) const { return next_master_time(t, master_step_s, t_end()); }
};

// Free relaxation at constant temperature.
struct RelaxStage {
  std::size_t iterations = 1000;
};

}  // namespace dem
