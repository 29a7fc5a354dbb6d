// The cohesive beam (André et al. CMAME 2012, GranOO): a co-rotational Euler-Bernoulli beam
// between two bonded elements carrying tension/compression, bending in two planes and torsion.
// Pure evaluator: kinematics and parameters in, force, moments and energy out; no state, no
// allocation, no I/O. Conventions (DESIGN §7):
//  - beam radius r = R_mu (r_i + r_j) / 2, S = pi r^2, I = pi r^4 / 4, J = pi r^4 / 2,
//    G_mu = E_mu / (2 (1 + nu_mu));
//  - at bonding both elements have identity orientation and the beam triad is frame0, taking
//    the lab x axis onto the initial chord e0; the end frames are A_k = q_k frame0 and a_k is
//    their first axis;
//  - bending rotation of end k relative to the chord: phi_k = e x a_k (sine of the angle);
//  - twist psi: the twist angle about x of A_i^-1 A_j (swing-twist decomposition).
#pragma once

#include "core/types.hpp"

#include <cmath>

namespace dem {

struct BeamStiffness {
  double l0 = 0;       // current free length l0(T) [m]
  double k_axial = 0;  // E S / l0_initial [N/m]
  double k_bend = 0;   // E I / l0_initial [N m]
  double k_twist = 0;  // G J / l0_initial [N m]
};

struct BeamKinematics {
  Vec3 xi, xj;  // centres [m]
  Quat qi, qj;  // orientations
  Quat frame0;  // beam triad at bonding
};

struct BeamResult {
  Vec3 force_j;   // force on j [N]; on i it is -force_j
  Vec3 torque_i;  // [N m]
  Vec3 torque_j;  // [N m]
  double virial;  // r_ij . f_i [N m], tension positive
  double energy;  // elastic energy [J]
};

// Beam stiffness coefficients for a beam of radius r and initial length l0 (see header).
inline BeamStiffness beam_stiffness(double E, double G, double beam_radius, double l0) {
  const double r2 = beam_radius * beam_radius;
  const double S = M_PI * r2;
  const double I = M_PI * r2 * r2 / 4.0;
  const double J = 2.0 * I;
  return {l0, E * S / l0, E * I / l0, G * J / l0};
}

// 2 atan2(y, x) for x > 0, |y| <= x: the twist angle of a swing-twist decomposition. Twist
// angles between bonded elements are tiny, so for |y/x| <= 0.05 an odd Taylor polynomial of
// atan to t^15 is used (first term left out: t^17/17 <= 4.5e-24, far below the last bit);
// beyond that, std::atan2. Both are deterministic; the polynomial also avoids libm's cost and
// any libm difference between machines for the common case.
inline double twist_angle(double y, double x) {
  const double t = y / x;
  if (!(std::fabs(t) <= 0.05)) return 2.0 * std::atan2(y, x);  // also 0/0 (a half-turn swing)
  const double t2 = t * t;
  const double p = 1.0 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11 +
                             t2 * (1.0 / 13 + t2 * (-1.0 / 15)))))));
  return 2.0 * t * p;
}

// The first axis of a unit quaternion's frame, q e_x q^-1: the first column of its rotation
// matrix (12 flops, against 30 for a general rotation of e_x).
inline Vec3 first_axis(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  return {1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)};
}

// Force and moments of one beam. Moment balance M_i + M_j + L e x F_j = 0 holds to round-off
// because the shear force is 6 E I / (l0 L) (phi_i + phi_j) x e with the current length L.
// Always inlined, so that a caller that does not read `energy` does not compute it.
__attribute__((always_inline)) inline BeamResult cohesive_beam(const BeamKinematics& k, const BeamStiffness& s) {
  const Vec3 d = k.xj - k.xi;
  const double L = d.norm();
  const Vec3 e = d / L;
  const Quat Ai = k.qi * k.frame0;
  const Quat Aj = k.qj * k.frame0;
  const Vec3 ai = first_axis(Ai);
  const Vec3 aj = first_axis(Aj);
  const Vec3 phi_i = e.cross(ai);
  const Vec3 phi_j = e.cross(aj);

  // Twist about the beam axis: swing-twist decomposition of the relative rotation.
  Quat rel = Ai.conjugate() * Aj;
  if (rel.w() < 0) rel.coeffs() = -rel.coeffs();
  const double psi = twist_angle(rel.x(), rel.w());

  const double delta = L - s.l0;
  const Vec3 phi_sum = phi_i + phi_j;
  BeamResult r;
  r.force_j = -s.k_axial * delta * e + (6.0 * s.k_bend / L) * phi_sum.cross(e);
  r.torque_i = -2.0 * s.k_bend * (2.0 * phi_i + phi_j) + s.k_twist * psi * e;
  r.torque_j = -2.0 * s.k_bend * (phi_i + 2.0 * phi_j) - s.k_twist * psi * e;
  r.virial = -d.dot(r.force_j);
  r.energy = 0.5 * s.k_axial * delta * delta +
             2.0 * s.k_bend * (phi_i.squaredNorm() + phi_i.dot(phi_j) + phi_j.squaredNorm()) +
             0.5 * s.k_twist * psi * psi;
  return r;
}

// The beam triad at bonding: the shortest rotation taking the lab x axis onto the chord.
inline Quat beam_frame0(const Vec3& xi, const Vec3& xj) {
  return Quat::FromTwoVectors(Vec3::UnitX(), (xj - xi).normalized());
}

}  // namespace dem
