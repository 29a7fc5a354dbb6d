// The co-simulation face's own state (DESIGN §2): master time, inputs, settings, reference
// lengths, and the digest of the recorded history of inputs and outputs. With EngineState it
// is the checkpoint model.
#pragma once

#include "thermodem/core/fnv1a.hpp"
#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/core/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace dem {

// How the faces are held: free (traction-free), or imposed macroscopic strains.
enum class Boundary : std::uint8_t { free = 0, imposed_strain = 1 };
inline constexpr unsigned kBoundaryCount = 2;
const char* boundary_name(Boundary b);
// The boundary of a name ("free", "imposed_strain"); false for another name.
bool boundary_from_name(const std::string& name, Boundary& out);

// When advance() relaxes after its ramp, and so what the master reads after a step:
//  none        never: the outputs along the ramp, the direct ramp's bits (a `dilatometry`
//              stage's); a step that holds the temperature does no DEM work
//  hold        only in a step that holds the temperature (a dwell: no ramp in the step);
//              a cooling or heating runs as the direct ramp
//  every_step  after every step's ramp: each communication point is relaxed to the criterion
//              (costs iterations in every step, and moves the trajectory off the direct ramp)
// Relaxing stops when, per iteration, every sigma changes by at most relax_sigma_tolerance_Pa
// and every eps by at most relax_eps_tolerance, kRelaxCalmIterations iterations in a row, or
// after relax_max_iterations. In a row: the sample's slowest mode (a breathing of the whole
// sample, about 400 iterations at 2,000 elements) slows to nothing at each of its turns; with
// 3 or 10 calm iterations a 2,000-element dwell stopped at such a turn 1,330 iterations in,
// 1.6e-6 in strain from the relaxed state, with 30 after 2,085, at 4.3e-7 (the figures of
// fmi_wrapper/README.md "Ramp and relaxation").
enum class Relaxation : std::uint8_t { none = 0, hold = 1, every_step = 2 };
inline constexpr unsigned kRelaxCalmIterations = 30;
inline constexpr unsigned kRelaxationCount = 3;
const char* relaxation_name(Relaxation r);
// The mode of a name ("none", "hold", "every_step"); false for another name.
bool relaxation_from_name(const std::string& name, Relaxation& out);
// The names a refused name is told to choose from: "'none', 'hold' or 'every_step'".
std::string relaxation_choices();
std::string boundary_choices();

// The stepper's thermal mode (scenario `stepper.thermal`, docs/thermal.md "The stepper in thermal
// mode"; stepper/stepper_thermal.cpp): a temperature per element conducted through the bond
// network (thermal/conduction.hpp) in thermal steps of time_step_s on a fixed grid of master time,
// the box faces in `faces` in convection with the surroundings at the inputs T_inf and h
// (Stepper::set_surroundings), the others adiabatic; after each thermal step iterations_per_step
// explicit iterations, as the thermal stage staggers them. The input T is not used. Off: the
// uniform mode, whose bits do not depend on these fields.
struct ThermalStepping {
  bool on = false;
  double time_step_s = 0;                   // the thermal step [s], > 0 when on
  std::uint8_t scheme = 1;                  // ThermalScheme: 0 explicit, 1 implicit (backward Euler)
  std::uint64_t iterations_per_step = 1000;
  double broken_conductance_fraction = 0;
  std::uint8_t faces = 0x3f;                // bit f: box face f (dem::Face) exchanges with the surroundings
  double initial_T_K = 0;                   // > 0: a uniform field to start from; 0: the engine's
};
// Throws std::invalid_argument naming the key (thermal.<key>) for a mode that cannot run.
void validate(const ThermalStepping& th, Boundary boundary);

// Each face's own surroundings in thermal mode, over the all-faces inputs T_inf and h
// (Stepper::set_face_surroundings; the FMU's T_inf_<face> and h_<face>, Python's
// set_face_surroundings): on face f, T_inf_K[f] > 0 replaces T_inf and h_W_per_m2_K[f] >= 0
// replaces h, each on its own; the follow values kFollowT_inf_K (0) and kFollowH (-1), the
// start, leave the all-faces input in force there. So a master that sets only T_inf and h
// runs as if the faces had no inputs of their own, bit for bit. A face's own value other than
// the follow value is refused for a face the scenario's stepper.thermal.faces does not list
// (it would act on nothing), and in uniform mode.
inline constexpr double kFollowT_inf_K = 0, kFollowH = -1;
struct FaceInputs {
  double T_inf_K[kFaceCount] = {kFollowT_inf_K, kFollowT_inf_K, kFollowT_inf_K,
                                kFollowT_inf_K, kFollowT_inf_K, kFollowT_inf_K};
  double h_W_per_m2_K[kFaceCount] = {kFollowH, kFollowH, kFollowH, kFollowH, kFollowH, kFollowH};
  bool any() const;  // a face has a value of its own
  // Face f's surroundings with the all-faces inputs T_inf and h.
  double T_inf_on(int f, double T_inf_all_K) const { return T_inf_K[f] > 0 ? T_inf_K[f] : T_inf_all_K; }
  double h_on(int f, double h_all) const { return h_W_per_m2_K[f] >= 0 ? h_W_per_m2_K[f] : h_all; }
};
// The name of face f's own input: "T_inf_x_minus", "h_z_plus" (the FMU's variable).
std::string face_input_name(int f, bool h);
// Empty when `value` may be face f's own T_inf (h: false) or h (true) under `th`, else why not,
// naming the input: not finite, out of range, or not the follow value on a face not in convection.
std::string face_input_error(const ThermalStepping& th, int f, bool h, double value);

struct StepperSettings {
  double max_dT_per_iteration_K = kDefaultRamp_K_per_iteration;  // ramp limit
  Relaxation relaxation = Relaxation::hold;
  double relax_sigma_tolerance_Pa = 1e3;       // per iteration, on each of sigma_xx, _yy, _zz
  double relax_eps_tolerance = 1e-9;           // per iteration, on each of eps_xx, _yy, _zz
  std::uint64_t relax_max_iterations = 5000;   // cap on relaxation iterations per advance()
  Boundary boundary = Boundary::free;
  // The ramp's increment adapted to the kinetic against the elastic energy
  // (core/temperature_ramp.hpp; off by default); with it a ramp moves in increments of at most
  // max_dT_per_iteration_K, off the fixed ramp's grid. Only with Boundary::free.
  RampControl ramp_control;
  ThermalStepping thermal;
};
// Throws std::invalid_argument naming the setting for a value out of range.
void validate(const StepperSettings& s);

// Outputs of the stepper after an advance (units in the names); their table, as the FMU and
// Python name them: stepper/stepper_outputs.hpp.
struct StepperOutputs {
  double master_time_s = 0;
  std::uint64_t iteration = 0;
  double T_K = 0;
  double sigma_Pa[3] = {0, 0, 0};   // sigma_xx, sigma_yy, sigma_zz from the face forces
  double eps[3] = {0, 0, 0};        // eps_xx, eps_yy, eps_zz from the box lengths, vs reference
  std::uint64_t broken_bonds = 0;
  double crack_area_density_per_m = 0;  // S_c: the broken bonds' facet areas per volume [1/m]
  // S_G: the crack surface the dissipated fracture energy stands for, per volume [1/m]
  // (Engine::dissipated_crack_area_density(); S_c where no bond softens)
  double dissipated_crack_area_density_per_m = 0;
  std::uint64_t bonds = 0;
  std::uint64_t softening_bonds = 0;    // bonds in the softening law (failure.rule softening)
  // The mean K / U over the ramps since the stepper's first break (StepperState::kinetic_ratio;
  // 0 before it): guards.cracking_kinetic_ratio's measure.
  double cracking_kinetic_ratio = 0;
  // The temperature field's smallest and largest values and its mean over the box faces (each
  // element weighted by its cell's share of the faces), in thermal mode; else T_K [K].
  double T_min_K = 0, T_max_K = 0, T_face_K = 0;
};

// One advance() as recorded: the input it was given and the outputs after it.
struct HistoryRecord {
  double master_dt_s = 0;
  double input_T_K = 0;
  double input_eps[3] = {0, 0, 0};
  bool thermal = false;  // thermal mode: its inputs below, and the field's range, are folded in too
  double input_T_inf_K = 0, input_h_W_per_m2_K = 0;
  FaceInputs input_faces;
  StepperOutputs outputs;
};

// The recorded history as a digest of bounded size: how many advances it holds and an FNV-1a
// 64 checksum of them, each record folded in as its 16 values (HistoryRecord's fields in
// order: master_dt_s, input_T_K, input_eps[3], then the outputs' master_time_s, iteration,
// T_K, sigma_Pa[3], eps[3], broken_bonds, bonds) as 8-byte little-endian words. The records
// themselves go to whoever keeps them (Stepper::last_record(); the CLI's history.csv), and
// the digest tells whether a kept history is the one this state went through. The crack surface
// and the softening bonds are not folded in: they follow from the bond state the state holds;
// nor is the cracking K / U, which the state holds (StepperState::kinetic_ratio). In thermal mode
// four words follow: input_T_inf_K, input_h_W_per_m2_K, then the outputs' T_min_K and T_max_K;
// and when a face has an input of its own (FaceInputs::any), twelve more: input_faces' T_inf_K[6]
// then h_W_per_m2_K[6] (a record without them has the digest it had before faces had inputs).
struct HistoryDigest {
  std::uint64_t records = 0;
  std::uint64_t checksum = kFnvOffset;
};
// The digest with one more record.
HistoryDigest extended(const HistoryDigest& d, const HistoryRecord& r);

struct StepperState {
  StepperSettings settings;
  double master_time_s = 0;
  double input_T_K = 0;
  double input_eps[3] = {0, 0, 0};  // imposed strains (Boundary::imposed_strain)
  // The surroundings (thermal mode): T_inf [K] and the heat transfer coefficient h [W/(m^2 K)].
  double input_T_inf_K = 0, input_h_W_per_m2_K = 0;
  FaceInputs input_faces;  // each face's own surroundings over those
  Vec3 reference_length = Vec3::Zero();  // box lengths of the reference state [m]
  // The ramp under way (it continues across advances): the temperature it started from, the
  // whole increments done since, and its direction (+1 heating, -1 cooling, 0 none: the next
  // ramp starts from the sample's temperature).
  double ramp_anchor_K = 0;
  std::uint64_t ramp_increments = 0;
  std::int8_t ramp_direction = 0;
  // A controlled ramp's elastic energy U as last evaluated [J] (< 0: not yet), every
  // kRampEnergyEvery iterations of the engine.
  double ramp_energy_J = -1;
  // The cracking measure (guards.cracking_kinetic_ratio, stepper/step_guard.hpp): the broken
  // bonds when the stepper was made, whether one has broken since (checked after every ramp
  // iteration), then K / U over the ramps as a dilatometry samples it (core/temperature_ramp.hpp)
  // and the ramp iterations run since.
  std::uint64_t broken_start = 0;
  bool cracked = false;
  KineticRatioStats kinetic_ratio;
  std::uint64_t cracking_iterations = 0;
  HistoryDigest history;
};

}  // namespace dem
