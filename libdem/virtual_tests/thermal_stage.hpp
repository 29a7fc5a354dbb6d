// The thermal stage (stages.hpp's ThermalStage) as a resumable runner, next to the dilatometry:
// heat conduction through the bond network (thermal/conduction.hpp) staggered with the
// mechanics. Each step() is one thermal step: the faces' conditions at the step's end time (the
// schedules), one conduction step of the field, the field to the engine (each bond's free length
// from its ends' mean temperature), then the mechanics brought to its quasi-static state for
// that field (an optional static equilibrium, then the stage's explicit iterations, which also
// check the failure criterion), and the network told of the bonds that broke.
//
// Between two steps the runner's state is the engine's (its temperature field) and the StageState
// (thermal steps done, the field's range, the first break's time), so a run restored from a
// checkpoint continues bit for bit: the network is derived again from the engine.
#pragma once

#include "thermodem/thermal/conduction.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <functional>
#include <memory>

namespace dem {

// Brings an engine to its static equilibrium (mechanics: static; libdem/static provides it).
using Equilibrate = std::function<void(Engine&)>;

// The thermal settings of a stage at time t: its faces' conditions (schedules taken at t).
ThermalSettings thermal_settings_at(const ThermalStage& stage, double t_s);
// Throws std::invalid_argument naming the key for a stage that cannot run (duration, step,
// scheme, faces, schedules).
void check_thermal_stage(const ThermalStage& stage);

struct ThermalResult {
  double duration_s = 0, time_step_s = 0;
  std::uint64_t steps = 0, iterations = 0, broken_bonds = 0;  // in the stage
  double T_start_K = 0, T_end_K = 0;  // the volume-weighted mean (Engine::temperature())
  double T_min_K = 0, T_max_K = 0;    // the field's range over the stage (step ends)
  double heat_capacity_J_per_K = 0;   // sum C_i
  double volume_m3 = 0;               // sum Omega_i
  double outer_face_area_m2 = 0;      // the six box faces' shares added up
  double first_break_time_s = -1;     // < 0: no break
};

class ThermalRun {
 public:
  // A new stage on `engine` (a uniform field at initial_T_K when given, else the engine's field
  // or its uniform temperature as a field), or one continued from `from`. `equilibrate` is
  // required with mechanics static. Throws std::invalid_argument for a bad stage.
  ThermalRun(Engine& engine, const ThermalStage& stage, const StageState* from = nullptr, Equilibrate equilibrate = {});
  ~ThermalRun();
  bool done() const { return s_.step >= steps_; }
  const char* step();  // "thermal"
  const StageState& state() const { return s_; }
  double fraction() const { return steps_ ? static_cast<double>(s_.step) / static_cast<double>(steps_) : 1.0; }
  double time() const { return time_after(s_.step); }  // the stage's time now [s]
  const ThermalNetwork& network() const { return *net_; }
  // Once done(): the results (restores a frozen stage's breaking flag, frees held faces).
  ThermalResult finish();

 private:
  double time_after(std::uint64_t k) const;
  Engine& engine_;
  const ThermalStage& stage_;
  Equilibrate equilibrate_;
  std::unique_ptr<ThermalNetwork> net_;
  double dt_ = 0;
  std::uint64_t steps_ = 0;
  StageState s_;
};

}  // namespace dem
