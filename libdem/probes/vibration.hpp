// The quasi-staticity measure of the physics guards (guards.hpp): the kinetic energy of the
// motion beyond a homogeneous expansion and stretch (vibration: the elements' kinetic energy
// less that of the mass-weighted least-squares velocity field u + diag(edot) (x - c)) against
// the bonds' elastic energy U, or against a hundredth of the blocked thermal energy
// sum_b k_axial l0^2 (|alpha dT| + 1e-12)^2 / 2 when U is less. The measure of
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
Vibration vibration(const Engine& engine);

// stage_end_warnings() with the vibration of this state already measured.
std::vector<GuardWarning> stage_end_warnings(const Engine& engine, const GuardSettings& g, const StageEnd& stage,
                                             const Vibration& v);

}  // namespace dem
