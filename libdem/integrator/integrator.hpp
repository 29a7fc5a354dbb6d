// Explicit time integration of translations and rotations (paper section 4.2).
//  - velocity Verlet (default): v += dt/2 a; x += dt v; forces; v += dt/2 a;
//  - Tchamwa-Wielgosz (paper ref. 15): x += dt v + phi dt^2 a; v += dt a; phi = 1 is the
//    undamped Stormer-Verlet trajectory, phi > 1 damps high frequencies
//    (stable for omega dt <= 2 / sqrt(2 phi - 1)).
// Rotations use the same update on the rotation vector, applied as a left quaternion
// increment exp(theta / 2) q and normalised every step. Spheres have isotropic inertia, so
// d(omega)/dt = torque / I exactly (no gyroscopic term).
// Optional Cundall non-viscous local damping: each acceleration component a is replaced by
// a - lambda |a| sign(v), which leaves equilibria unchanged and speeds quasi-static relaxation.
#pragma once

#include "thermodem/core/element_store.hpp"
#include "thermodem/core/thread_team.hpp"

namespace dem {

enum class Scheme { velocity_verlet, tchamwa_wielgosz };

struct IntegratorSettings {
  Scheme scheme = Scheme::velocity_verlet;
  double phi = 1.0;            // Tchamwa-Wielgosz parameter (>= 1)
  double local_damping = 0.0;  // lambda in [0, 1)
  double time_step_s = 0.0;
};

// First part of an iteration, from the forces at the current positions: VV half kick and
// drift, or the whole Tchamwa-Wielgosz update. Imposed components move at their velocity.
// On `threads` members of `team` (the engine's); without a team, on a team of its own.
void integrate_predict(ElementStore& el, const IntegratorSettings& s, ThreadTeam& team, int threads);
void integrate_predict(ElementStore& el, const IntegratorSettings& s, int threads);

// Second part, after the new forces: the second VV half kick (nothing for Tchamwa-Wielgosz).
void integrate_correct(ElementStore& el, const IntegratorSettings& s, ThreadTeam& team, int threads);
void integrate_correct(ElementStore& el, const IntegratorSettings& s, int threads);

// Left-multiplies q by the rotation of rotation vector theta (lab frame) and normalises: the
// scalar reference of integrate_predict's rotation, bit for bit. cos and sin of |theta| / 2 come
// from Taylor polynomials where |theta| <= 0.2 rad, from the C library beyond.
Quat rotate_by(const Quat& q, const Vec3& theta);

}  // namespace dem
