// Parameters of the virtual tests a scenario chains (paper section 4.6.1 and 5.1).
#pragma once

#include "thermodem/core/master_time.hpp"
#include "thermodem/core/piecewise_linear.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dem {

// How a dilatometry or tensile stage is solved: explicit damped dynamics (the paper's), or
// static equilibrium (libdem/static: the zero-rate limit of an elastic stage, one solve per
// point; a breakable cooling is solved statically up to just before its first break and
// explicitly from there), or, for a cooling only, a sequence of static equilibria through its
// break events (libdem/static/sequential_cooling.hpp: the zero-rate limit of a damaged cooling).
enum class StageSolver : std::uint8_t { explicit_dynamics = 0, static_equilibrium = 1, sequential = 2 };
inline constexpr const char* kStageSolverNames[] = {"explicit", "static", "sequential"};  // by value, as in scenarios
inline constexpr int kElasticStageSolvers = 2;  // the first two: a tensile or thermal stage's choices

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
  double dT_per_iteration_K = kDefaultRamp_K_per_iteration;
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
  double temperature_at(double t) const { return piecewise_linear(points, t, &SchedulePoint::t_s, &SchedulePoint::T_K); }
  // The master time after a step from t: t + master_step_s, or t_end when that reaches it
  // (core/master_time.hpp's tolerance).
  double next_time(double t) const { return next_master_time(t, master_step_s, t_end()); }
};

// Free relaxation at constant temperature.
struct RelaxStage {
  std::size_t iterations = 1000;
};

// A value against the thermal stage's time t [s]: constant (one point), or linear between
// points (t strictly increasing) and held constant outside them.
struct TimeFunction {
  std::vector<std::pair<double, double>> points;  // (t [s], value)
  double at(double t) const {
    return piecewise_linear(points, t, &std::pair<double, double>::first, &std::pair<double, double>::second);
  }
};

// One box face's thermal condition in a thermal stage (thermal/conduction.hpp's FaceCondition):
// adiabatic (the default); a held temperature `value` [K]; an inward flux `value` [W/m^2];
// convection h (T - T_inf), `value` T_inf [K] and `h` [W/(m^2 K)]. Each may follow a schedule.
struct ThermalFaceSpec {
  std::uint8_t kind = 0;  // FaceCondition
  TimeFunction value, h;
};

// Heat conduction through the bond network (thermal/conduction.hpp) for duration_s, in thermal
// steps of time_step_s, staggered with the mechanics: after each thermal step every bond's free
// length follows its ends' mean temperature (Engine::set_temperature_field()), and the mechanics
// is brought to its quasi-static state by `iterations_per_step` damped explicit iterations, or
// (mechanics static) by a static equilibrium first (libdem/static), the iterations then only
// checking the failure criterion.
struct ThermalStage {
  double duration_s = 1;
  double time_step_s = 0;           // 0: the explicit scheme's 0.9 of its stable step (implicit: required)
  std::uint8_t scheme = 1;          // ThermalScheme: 0 explicit, 1 implicit (backward Euler)
  double initial_T_K = 0;           // > 0: a uniform field at it to start; 0: the engine's (its field or T)
  double broken_conductance_fraction = 0;
  ThermalFaceSpec faces[6];         // by dem::Face
  StageSolver mechanics = StageSolver::explicit_dynamics;
  std::size_t iterations_per_step = 1000;
  bool frozen = false;              // no bond breaks (a thermal-stress measurement)
  // Box faces held as rollers during the stage (their elements' normal displacement component
  // fixed, by dem::Face); freed at its end.
  std::vector<int> held_faces;
};

}  // namespace dem
