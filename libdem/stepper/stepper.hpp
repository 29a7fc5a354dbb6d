// The stepper (DESIGN §2): the co-simulation face of the engine. Temperature (and optionally
// imposed strains) in; stresses, strains and crack counts out; master time advanced by
// advance(h), which maps it to DEM iterations: the temperature ramp toward the input goes on
// from the previous advance at max_dT_per_iteration (so a schedule cut into master steps of
// any size costs the direct ramp's iterations and, with steps of whole increments, gives its
// bits), then the relaxation the settings choose (StepperSettings::relaxation).
#pragma once

#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper_state.hpp"
#include "thermodem/thermal/conduction.hpp"

#include <memory>

namespace dem {

// What one advance() did (the step guard reads it, stepper/step_guard.hpp): the iterations of
// its ramp and of its relaxation, the whole increments its fixed ramp had done before it
// (StepperState::ramp_increments, 0 for a ramp it started), and whether the relaxation stopped
// at its criterion (calm) rather than at relax_max_iterations.
struct AdvanceReport {
  std::uint64_t ramp_iterations = 0, relax_iterations = 0, ramp_increments_before = 0;
  bool relaxed = false;  // a relaxation ran and ended calm
  std::uint64_t thermal_steps = 0;  // thermal mode: the thermal steps of the advance
};

class Stepper {
 public:
  // A new stepper: the engine's current box lengths become the strain reference, and the
  // input temperature starts at the engine's temperature.
  Stepper(Engine engine, const StepperSettings& settings);
  // A stepper restored from a checkpoint (engine state and stepper state).
  Stepper(Engine engine, StepperState state);

  void set_temperature(double kelvin);            // input [K]; throws for a non-finite or <= 0 value
  void set_imposed_strain(const double eps[3]);   // input [1]; used when boundary = imposed_strain
  // Inputs of the thermal mode: the surroundings' temperature T_inf [K] (> 0) and the heat
  // transfer coefficient h [W/(m^2 K)] (>= 0) of the faces in convection; throws for others. In
  // uniform mode they are kept and not used.
  void set_surroundings(double T_inf_K, double h_W_per_m2_K);
  // Face f's own surroundings over those (FaceInputs, stepper_state.hpp): T_inf_K > 0 and
  // h >= 0 replace the all-faces inputs on f, kFollowT_inf_K (0) and kFollowH (-1) follow them;
  // throws (face_input_error's reason) for other values, and for a value of its own on a face
  // not in convection or in uniform mode.
  void set_face_surroundings(Face f, double T_inf_K, double h_W_per_m2_K);
  // Advances master time by dt >= 0 [s]; records the inputs and the outputs in the history
  // (last_record(), folded into state().history).
  void advance(double master_dt_s);

  StepperOutputs outputs() const;
  // The record of the last advance (zeros before the first advance of this object).
  const HistoryRecord& last_record() const { return last_record_; }
  // The last advance's iterations (zeros before the first advance of this object).
  const AdvanceReport& last_advance() const { return last_advance_; }
  const StepperState& state() const { return state_; }
  const Engine& engine() const { return engine_; }
  Engine& engine() { return engine_; }
  // The conduction network of the thermal mode (null in uniform mode).
  const ThermalNetwork* network() const { return net_.get(); }

 private:
  void impose_boundary(std::uint64_t ramp_iterations);
  std::uint64_t ramp(double target_K);  // returns the ramp iterations
  std::uint64_t controlled_ramp(double target_K);
  void relax();  // fills last_advance_'s relaxation fields
  void note_cracking(bool sample);
  void record(double master_dt_s);
  // stepper_thermal.cpp: the field and network at the start (fresh) or of a restored state.
  void start_thermal(bool fresh);
  void thermal_advance(double master_dt_s);
  void thermal_step(double dt_s);
  void thermal_outputs(StepperOutputs& o) const;

  Engine engine_;
  StepperState state_;
  HistoryRecord last_record_;
  AdvanceReport last_advance_;
  std::unique_ptr<ThermalNetwork> net_;  // thermal mode
};

}  // namespace dem
