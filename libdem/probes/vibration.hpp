// The quasi-staticity measure of the physics guards (guards.hpp): the kinetic energy of the
// motion beyond a homogeneous expansion and stretch (vibration: the elements' kinetic energy
// less that of the mass-weighted least-squares velocity field u + diag(edot) (x - c)) against
// the bonds' elastic energy U, or against a hundredth of the blocked thermal energy
// sum_b k_axial l0^2 (|alpha dT| + 1e-12)^2 / 2 when U is less (dT = T - T0, or load_offset_K). The measure of
// guards.kinetic_strain_ratio, at a stage's end (stage_end_warnings) and at a stepper's quiet
// points (stepper/step_guard.hpp). One pass over the elements and one over the bonds.
#pragma once

#include "thermodem/probes/guards.hpp"

#include <vector>

namespace dem {

struct Vibration {
  double kinetic_J = 0, elastic_J = 0, reference_J = 0;
  double ratio = 0;  // kinetic_J / reference_J (0 when the reference is 0)
};
// load_offset_K: a temperature offset from T0 the blocked thermal energy is taken at when it is
// larger than the sample's |T - T0| (a stepper's ramp that started further from T0: heating
// back toward the stress-free temperature, the sample stores less and less, and vibration is
// judged against the load the ramp came from).
Vibration vibration(const Engine& engine, double load_offset_K = 0);

// stage_end_warnings() with the vibration of this state already measured.
std::vector<GuardWarning> stage_end_warnings(const Engine& engine, const GuardSettings& g, const StageEnd& stage,
                                             const Vibration& v);

}  // namespace dem
