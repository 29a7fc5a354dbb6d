// Virtual dilatometry and tensile tests, relaxation and thermal schedules on an engine (paper
// sections 4.6.1 and 5.1; DESIGN §2), each as a resumable runner: a runner advances its stage
// one iteration (a schedule: one advance) per step(), and its state() between two steps is a
// plain value (StageState) from which another runner continues bit for bit (a checkpoint).
// The run_* functions run a whole stage.
#pragma once

#include "thermodem/engine/engine.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/stage_state.hpp"
#include "thermodem/virtual_tests/stages.hpp"

#include <functional>

namespace dem {

// Called after every iteration of a stage with the stage name, so a driver can sample.
using StageObserver = std::function<void(const char* stage)>;

// A stage's start on `engine` (its iteration, temperature, box lengths, broken bonds).
StageState start_of(const Engine& engine, StageKind kind);
// A state to continue from: of this kind, else std::invalid_argument.
const StageState& continued(const StageState& from, StageKind kind);

struct AlphaFitResult {
  AlphaFit fit;
  Vec3 alpha_M;            // slope of (L - L_start) / L_start against T [1/K]
  std::size_t points = 0;  // iterations inside the range
};

struct DilatometryResult {
  double T_start_K = 0, T_end_K = 0;
  Vec3 length_start, length_end;   // [m]
  Vec3 alpha_M;                    // eq. (21)-(23) [1/K]
  double residual_force_ratio = 0; // max element force / (mean k_axial l0 |alpha dT|), after relaxing
  std::size_t iterations = 0;
  std::size_t broken_start = 0, broken_end = 0;  // broken-bond counts
  double first_break_T_K = 0;                    // temperature of the first break, if any
  double hydrostatic_matrix_Pa = 0;              // mean (1/3) tr sigma_i per phase at the end
  double hydrostatic_inclusion_Pa = 0;
  double hydrostatic_inclusion_core_Pa = 0;      // over inclusion elements with no interface bond
  std::vector<AlphaFitResult> fits;
  // The ramp's iterations; with rate control also those below the largest increment.
  std::size_t ramp_iterations = 0, slow_iterations = 0;
  // K / U, the kinetic energy over the bonds' elastic energy, over the ramp after the stage's
  // first break (largest, mean and the number of samples; 0 without a break): the measure of
  // the rate study (docs/paper-reproduction.md) and of guards.cracking_kinetic_ratio. A
  // controlled ramp samples it before every iteration (the U it reads is at most
  // kRampEnergyEvery iterations old), a fixed ramp after every kRampEnergyEvery-th iteration
  // of the engine.
  double kinetic_ratio_peak = 0, kinetic_ratio_mean = 0;
  std::uint64_t kinetic_ratio_samples = 0;
};

// The ramp of a dilatometry from T0 (core/temperature_ramp.hpp, the Stepper's): its number of
// increments, and the temperature after increment k (1 <= k <= that number).
std::uint64_t ramp_increments(const DilatometryStage& stage, double T0);
double ramp_temperature(const DilatometryStage& stage, double T0, std::uint64_t k);
// A dilatometry's state at its start: fresh from the engine, or `from` checked against the
// stage (its kind and fit count); the stage's ramp checked (delta_T_K != 0, dT_per_iteration_K > 0).
StageState dilatometry_start(const Engine& engine, const DilatometryStage& stage, const StageState* from);
// Adds (T, eps) to each of the stage's fits whose window holds T.
void add_fit_samples(const DilatometryStage& stage, StageState& s, double T, const Vec3& eps);

// Ramps the temperature by stage.delta_T_K, one dT_per_iteration_K per iteration (or, with
// stage.control, increments of at most that adapted to K / U), relaxes, and measures
// alpha_M = dL / (dT L_start) along x, y, z.
class DilatometryRun {
 public:
  // A new stage on `engine` (its state now is the start), or one continued from `from` (a
  // dilatometry StageState of this stage). Throws std::invalid_argument for a bad stage.
  DilatometryRun(Engine& engine, const DilatometryStage& stage, const StageState* from = nullptr);
  bool done() const;
  // One iteration (ramp or relax); returns the name of its part ("dilatometry" or
  // "dilatometry_relax"). Only while !done().
  const char* step();
  const StageState& state() const { return s_; }
  // The stage's fraction done: iterations done / ramp + relax iterations.
  double fraction() const;
  // The results, once done().
  DilatometryResult result() const;

 private:
  const char* controlled_step();
  void record(bool fit_point);
  Engine& engine_;
  const DilatometryStage& stage_;
  std::uint64_t ramp_ = 0;
  StageState s_;
};
DilatometryResult run_dilatometry(Engine& engine, const DilatometryStage& stage, const StageObserver& observe = {});
// A dilatometry's results from the engine now and the stage's state (the explicit and the
// static runner's).
DilatometryResult dilatometry_result(const Engine& engine, const DilatometryStage& stage, const StageState& s);

struct TensileResult {
  double strain_xx = 0, strain_yy = 0, strain_zz = 0;  // eq. (30), relative to the stage start
  double stress_xx_Pa = 0;                              // eq. (29)
  double E_M_Pa = 0;                                    // eq. (31) at the end of loading
  double nu_M = 0, nu_My = 0, nu_Mz = 0;                // eq. (32)-(33)
  double E_M_fit_Pa = 0;    // least-squares slope of sigma_xx against eps_xx over the loading
  std::size_t iterations = 0;
  bool failed = false;         // a sudden stress drop was seen (Figure 10c)
  double sigma_f_M_Pa = 0;     // peak sigma_xx before the drop (when failed)
  double peak_force_N = 0;     // the load at the sigma_xx peak: the peak x the cross-section Ly Lz there [N]
  double strain_at_peak = 0;
  std::size_t broken_bonds = 0;  // broken during the test
};

// Strains of the current state relative to reference box lengths.
Vec3 strain_from(const BoxProbe& p, const Vec3& reference_length);

// Pulls S_x- and S_x+ apart along x at stage.displacement_per_iteration_m each until
// eps_xx reaches stage.max_strain (or failure, when stop_at_failure), holds, then frees
// the faces. E_M and nu_M are taken at the end of loading, or at the peak when it failed.
class TensileRun {
 public:
  // A new test (sets the faces' velocities and, when frozen, stops breaking) or one continued
  // from `from` (the engine's state then already holds those settings).
  TensileRun(Engine& engine, const TensileStage& stage, const StageState* from = nullptr);
  bool done() const { return done_; }
  const char* step();  // "tensile" (loading) or "tensile_hold"
  const StageState& state() const { return s_; }
  // The stage's fraction done: eps_xx / max_strain over the loading, then the hold's
  // iterations, weighted by the iterations each takes (a test that fails ends before 1).
  double fraction() const;
  // Once done(): frees the faces, restores the breaking flag, returns the results.
  TensileResult finish();

 private:
  void end_loading();
  Engine& engine_;
  const TensileStage& stage_;
  std::uint64_t cap_ = 0;  // bound on the loading iterations
  bool done_ = false;
  StageState s_;
};
TensileResult run_tensile(Engine& engine, const TensileStage& stage, const StageObserver& observe = {});
// The end of a tensile test whose loading is over (the explicit and the static runner's):
// frees the faces, restores the breaking flag, returns the results.
TensileResult tensile_result(Engine& engine, const StageState& s);

// Free relaxation for a number of iterations.
class RelaxRun {
 public:
  RelaxRun(Engine& engine, const RelaxStage& stage, const StageState* from = nullptr);
  bool done() const { return s_.step >= stage_.iterations; }
  const char* step();  // "relax"
  const StageState& state() const { return s_; }
  double fraction() const;  // iterations done / iterations

 private:
  Engine& engine_;
  const RelaxStage& stage_;
  StageState s_;
};
void run_relax(Engine& engine, const RelaxStage& stage, const StageObserver& observe = {});

struct ScheduleResult {
  double T_start_K = 0, T_end_K = 0;
  double T_min_K = 0, T_max_K = 0;  // the range the stage went through (its start and advance ends)
  double master_time_s = 0;         // the schedule's master time at the end
  std::uint64_t advances = 0, iterations = 0, broken_bonds = 0;  // in the stage
  double strain_end[3] = {0, 0, 0}; // the stepper's strains at the end
};

// A thermal schedule through a Stepper: one advance per step(), master steps of
// stage.master_step_s (the last one shortened), input T at the end of each step.
class ScheduleRun {
 public:
  ScheduleRun(Stepper& stepper, const ScheduleStage& stage, const StageState* from = nullptr);
  bool done() const;
  void step();
  const StageState& state() const { return s_; }
  double fraction() const;  // master time done / the schedule's span
  ScheduleResult result() const;

 private:
  Stepper& stepper_;
  const ScheduleStage& stage_;
  StageState s_;
};

}  // namespace dem
