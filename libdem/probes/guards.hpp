// Physics guards: checks of a running engine's state that tell a run gone wrong from
// a result. They read the state only (the engine's bits do not change) and cost one pass over
// the elements, so a driver runs them at its output interval, before every checkpoint it
// writes and at the end of every stage, never per bond in the iteration loop.
//
// Fatal faults (check_state() throws PhysicsFault): a non-finite temperature, position,
// velocity, angular velocity, force or torque; an element further outside the sample's box
// than GuardSettings::escape_fraction of the box side. Doubtful states are the caller's to
// report as warnings: kinetic energy above GuardSettings::kinetic_energy_factor times
// loading_energy_bound(), a relaxation ending above GuardSettings::residual_force_ratio, and a
// stage whose results are not quasi-static (stage_end_warnings()).
#pragma once

#include "thermodem/engine/engine.hpp"

#include <optional>
#include <utility>
#include <vector>
#include <stdexcept>
#include <string>

namespace dem {

// The thresholds (scenario key `guards:`, docs/reliability.md). +inf switches a guard off.
struct GuardSettings {
  // An element whose centre lies further outside the sample's box [box_min, box_max] than this
  // fraction of the box side along that axis has left the sample: fatal. 10 %: thermal strains
  // (|alpha dT| < 1 %) and the tensile tests' strains (< 1 %) move the faces by far less, a
  // broken-off fragment drifting at the speeds a damped quasi-static run has does not get there,
  // an element thrown out by an instability does.
  double escape_fraction = 0.1;
  // Kinetic energy above this factor times loading_energy_bound(): a warning (see there).
  double kinetic_energy_factor = 10.0;
  // A dilatometry's relaxation ending with residual_force_ratio (largest unbalanced element
  // force over the mean blocked thermal bond force) above this: a warning (not relaxed: its
  // alpha_M is read off a sample still moving).
  double residual_force_ratio = 0.05;
  // Quasi-staticity where a stage reports its results (stage_end_warnings): the kinetic energy
  // above this fraction of the bonds' elastic energy (the kinetic energy of the motion beyond
  // a homogeneous expansion or stretch: vibration). Measured on a 1,000-element two-phase
  // cycle (docs/reliability.md): with local damping 0.3 a schedule ends at 3.5e-5, a frozen
  // tensile test at 3.0e-6; undamped both at 0.31, their elastic energy ringing through the
  // sample, and so through what the probes read.
  double kinetic_strain_ratio = 0.05;
  // A ramp that cracks the sample (bonds broke in it) with K / U, the kinetic energy over the
  // bonds' elastic energy, averaging above this after its first break: a warning (its damaged
  // state depends on the loading rate). Every damaged 10,000-element cooling of the rate study
  // (docs/paper-reproduction.md) whose K / U averaged above 2e-3 is rate-biased by 3 % or more on
  // E_M against its zero-rate limit; no rate measured there is within 1 % of it, so this is an
  // upper bound of the quasi-static ratio, not a convergence certificate.
  double cracking_kinetic_ratio = 2e-3;
  // A tensile test's secant E_M (eq. 31, at the end of loading) off the least-squares slope of
  // sigma_xx against eps_xx over the loading by more than this fraction: its stress-strain line
  // is not a line (quasi-static tests: within 3 %).
  double modulus_fit_mismatch = 0.1;
  // A tensile test's nu_M_y or nu_M_z further than this from the range of its phases'
  // calibrated nu_M (material files' `calibration.targets.nu_M`). Damage lowers nu_M: the
  // paper's damaged samples lie within 0.07 of it.
  double nu_calibration_offset = 0.1;
};

// A warning of a guard: the quantity measured, its value and threshold, and the message, which
// names the scenario key to change. `thermodem run` writes these into summary.json's
// `warnings`, the FMU into its log (logStatusWarning), Python into its warnings.
struct GuardWarning {
  std::string quantity;
  double value = 0, threshold = 0;
  std::string message;
};

// What a stage reports, for stage_end_warnings(): its scenario path ("stages[1].tensile"), the
// stage's own remedy (its loading rate's key), and for a tensile test its figures.
struct StageEnd {
  std::string path;  // "stages[1].tensile"; the FMU: "the step"
  std::string fix;   // "lower stages[1].tensile.displacement_per_iteration_m"
  struct Tensile {
    double E_secant_Pa = 0, E_fit_Pa = 0, nu_y = 0, nu_z = 0;
  };
  std::optional<Tensile> tensile;
  // The range of the phases' calibrated nu_M (Scenario::calibration, MaterialCalibration::nu_M), when known.
  std::optional<std::pair<double, double>> calibrated_nu;
  bool relaxed = false;   // the stage ends at rest under its thermal load: its residual force is checked
  // A dilatometry that cracked the sample: the mean K / U over its ramp after the first break
  // (DilatometryResult::kinetic_ratio_mean), and the key of its rate control
  // ("stages[0].dilatometry.rate_control", empty: none to name).
  std::optional<double> cracking_kinetic_ratio;
  std::string rate_control;
};

// The warning of a ramp that cracked the sample with K / U averaging `mean` after its first
// break above guards.cracking_kinetic_ratio (none at or below it, or with the guard off), naming
// st.path, st.fix and st.rate_control: stage_end_warnings()'s for a dilatometry, the step
// guard's for a Stepper (stepper/step_guard.hpp).
std::optional<GuardWarning> cracking_warning(const GuardSettings& g, const StageEnd& st, double mean);

// The physics guards on what a stage reports, at its end (the state its results are read
// from): kinetic against elastic energy, residual force (a relaxed end), and a tensile test's
// secant against fitted E_M and its nu_M (in (-1, 0.5), near the calibration), a cracking ramp's
// K / U (guards.cracking_kinetic_ratio: not quasi-static, rate-biased). Each warning
// names the key to change: integrator.local_damping while it is below the bundled scenarios'
// 0.3, and the stage's own remedy (StageEnd::fix).
std::vector<GuardWarning> stage_end_warnings(const Engine& engine, const GuardSettings& g, const StageEnd& stage);


// A fatal fault of the state; the message names the iteration, the element (and the bond where
// one is the source), the quantity and its value.
struct PhysicsFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws PhysicsFault for the first fatal fault found (temperature, then elements in index
// order: position, velocity, angular velocity, force, torque, then the escape test).
void check_state(const Engine& engine, double escape_fraction);

// The most elastic energy the loads can store in the bonds [J], against which kinetic energy is
// judged. Every bond deformed affinely by the largest free-length change the temperature makes
// (alpha_max dT, dT the largest |T - T0| of the run) plus the largest strain of the box (eps)
// stores E = sum_b k_axial,b l0,b^2 (alpha_max dT + eps)^2 / 2. By the principle of minimum
// potential energy the equilibrium under those loads stores no more than that (elements moving
// away from the blocked configuration only release energy), and the mechanical energy (kinetic
// + elastic) grows only by what the loads put in: damping and bond breaks take energy out. A
// kinetic energy many times E is therefore not stored energy released but energy the
// integration created (an unstable time step, a corrupted state) or an absurd load.
// dT and eps are the largest the run will reach (given: from its scenario's stages), or the
// current ones when larger (|T - T0| now; the box strain from the face sets, eq. 18-20, relative
// to the state at bonding), so the bound does not depend on where a run was resumed. A strain
// of 1e-12, four orders above the round-off of positions, is added so that a sample at rest at
// T0 (E = 0) does not warn of round-off motion.
class EnergyGuard {
 public:
  EnergyGuard(const Engine& engine, double max_temperature_offset_K, double max_strain);
  double bound(const Engine& engine) const;  // E above [J]
  // Raises the largest loads to at least |T - T0| and the box strain of `engine` now: for a
  // driver that does not know its loads in advance (the FMU: the master's inputs), the bound
  // then holds the largest loads seen, so the energy a sample releases after a load came back
  // down is judged against the load that stored it.
  void reach(const Engine& engine);
  double max_temperature_offset_K() const { return dT_max_; }
  double max_strain() const { return strain_max_; }

  // Kinetic energy above `factor` times bound() (factor +inf: never): the energy, that limit
  // and the warning that says so; nullopt when below. The one test of `thermodem run` and the FMU.
  struct Excess {
    double kinetic_J, limit_J;
    std::string message;
  };
  std::optional<Excess> excess(const Engine& engine, double factor) const;
  // Largest |L_a / L_a,bonding - 1| over the axes.
  double box_strain(const Engine& engine) const;

 private:
  double stiffness_sum_ = 0;  // sum_b k_axial l0^2 / 2 [J]
  double alpha_max_ = 0;      // [1/K]
  double dT_max_ = 0, strain_max_ = 0;
  Vec3 length_at_bonding_ = Vec3::Ones();
};

}  // namespace dem
