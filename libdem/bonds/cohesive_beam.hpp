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

#include "thermodem/core/types.hpp"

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

// The odd Taylor polynomial of 2 atan(t) to t^15, for |t| <= 0.05 (the next term,
// t^17/17 <= 4.5e-24, lies far below the last bit).
__attribute__((always_inline)) inline double twist_polynomial(double t) {
  const double t2 = t * t;
  const double p = 1.0 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11 +
                             t2 * (1.0 / 13 + t2 * (-1.0 / 15)))))));
  return 2.0 * t * p;
}

// Where twist_polynomial(y / x) is used for 2 atan2(y, x). False also for 0/0 (a half-turn).
__attribute__((always_inline)) inline bool twist_polynomial_applies(double t) { return std::fabs(t) <= 0.05; }

// 2 atan2(y, x) for x > 0, |y| <= x: the twist angle of a swing-twist decomposition. Twist
// angles between bonded elements are tiny, so the polynomial serves |y/x| <= 0.05 and
// std::atan2 the rest. Both are deterministic; the polynomial also avoids libm's cost and any
// libm difference between machines for the common case.
inline double twist_angle(double y, double x) {
  const double t = y / x;
  if (!twist_polynomial_applies(t)) return 2.0 * std::atan2(y, x);
  return twist_polynomial(t);
}

// The beam law on plain numbers: the one formulation that both cohesive_beam() (one beam, Eigen
// types) and the bond loop (all bonds, vectorised across them) compile. Every operation is an
// IEEE-rounded +, -, *, / or sqrt in a fixed order, so a vector lane gives the bits of the
// scalar code (with -ffp-contract=off). The quaternion products keep the operation order of
// Eigen's SSE2 quaternion product, so cohesive_beam() on Eigen types gives the same bits.
namespace beam_law {

struct Q {
  double w, x, y, z;
};

// a b, in the order of Eigen's SSE2 quat_product for double.
__attribute__((always_inline)) inline Q mul(const Q& a, const Q& b) {
  return {(a.w * b.w - a.y * b.y) - (a.z * b.z + a.x * b.x), (a.w * b.x + a.y * b.z) - (a.z * b.y - a.x * b.w),
          (a.w * b.y + a.y * b.w) + (a.z * b.x - a.x * b.z), (a.w * b.z - a.y * b.x) + (a.z * b.w + a.x * b.y)};
}

struct In {
  double dx, dy, dz;  // x_j - x_i [m]
  Q qi, qj;           // orientations
  Q frame0;           // beam triad at bonding
  double l0;          // current free length [m]
  double k_axial, k_bend, k_twist;
};

// |(x, y, z)| in the one order every length of the beam law uses.
__attribute__((always_inline)) inline double length(double x, double y, double z) {
  return std::sqrt((x * x + y * y) + z * z);
}

// Beam stiffness of a beam of radius r and initial length l0 (see the header's conventions).
struct Stiffness {
  double k_axial, k_bend, k_twist;
};
__attribute__((always_inline)) inline Stiffness stiffness(double E, double G, double r, double l0) {
  const double r2 = r * r;
  const double S = kPi * r2;
  const double I = kPi * r2 * r2 / 4.0;
  const double J = 2.0 * I;
  return {E * S / l0, E * I / l0, G * J / l0};
}

// Two beams end to end, each half as long: 2 a b / (a + b).
__attribute__((always_inline)) inline double series(double a, double b) { return 2.0 * a * b / (a + b); }

// The kinematics of a beam: chord, bending rotations and the relative rotation's twist part.
struct Kinematics {
  double L;              // current length [m]
  double ex, ey, ez;     // unit chord
  double pix, piy, piz;  // phi_i = e x a_i
  double pjx, pjy, pjz;  // phi_j = e x a_j
  double rel_x, rel_w;   // x and w of the relative rotation A_i^-1 A_j
};

struct Out {
  double fx, fy, fz;     // force on j [N]
  double tix, tiy, tiz;  // moment on i [N m]
  double tjx, tjy, tjz;  // moment on j [N m]
  double virial;         // r_ij . f_i [N m]
  double delta, psi;     // elongation [m] and twist [rad], for the energy
};

// Everything is passed and returned by value: inside an OpenMP simd loop, a local whose address
// is taken becomes an array per lane, and the loop no longer vectorises.
__attribute__((always_inline)) inline Kinematics kinematics(const In in) {
  Kinematics k;
  k.L = length(in.dx, in.dy, in.dz);
  k.ex = in.dx / k.L;
  k.ey = in.dy / k.L;
  k.ez = in.dz / k.L;
  const Q Ai = mul(in.qi, in.frame0);
  const Q Aj = mul(in.qj, in.frame0);
  // First axes of the end frames: the first columns of their rotation matrices.
  const double aix = 1.0 - 2.0 * (Ai.y * Ai.y + Ai.z * Ai.z), aiy = 2.0 * (Ai.x * Ai.y + Ai.w * Ai.z),
               aiz = 2.0 * (Ai.x * Ai.z - Ai.w * Ai.y);
  const double ajx = 1.0 - 2.0 * (Aj.y * Aj.y + Aj.z * Aj.z), ajy = 2.0 * (Aj.x * Aj.y + Aj.w * Aj.z),
               ajz = 2.0 * (Aj.x * Aj.z - Aj.w * Aj.y);
  k.pix = k.ey * aiz - k.ez * aiy;
  k.piy = k.ez * aix - k.ex * aiz;
  k.piz = k.ex * aiy - k.ey * aix;
  k.pjx = k.ey * ajz - k.ez * ajy;
  k.pjy = k.ez * ajx - k.ex * ajz;
  k.pjz = k.ex * ajy - k.ey * ajx;
  const Q rel = mul({Ai.w, -Ai.x, -Ai.y, -Ai.z}, Aj);
  k.rel_x = rel.x;
  k.rel_w = rel.w;
  return k;
}

// The twist ratio t, psi = 2 atan(t); the same for rel and -rel, so no sign flip is needed.
__attribute__((always_inline)) inline double twist_ratio(const Kinematics k) { return k.rel_x / k.rel_w; }

// The exact twist angle: rel taken with w >= 0, then the polynomial or atan2.
inline double exact_twist(const Kinematics k) {
  return k.rel_w < 0 ? twist_angle(-k.rel_x, -k.rel_w) : twist_angle(k.rel_x, k.rel_w);
}

// Forces, moments and virial from the kinematics and the twist angle psi.
__attribute__((always_inline)) inline Out forces(const In in, const Kinematics k, double psi) {
  Out o;
  o.psi = psi;
  o.delta = k.L - in.l0;
  const double sx = k.pix + k.pjx, sy = k.piy + k.pjy, sz = k.piz + k.pjz;  // phi_i + phi_j
  const double ca = -in.k_axial * o.delta, cb = 6.0 * in.k_bend / k.L;
  o.fx = ca * k.ex + cb * (sy * k.ez - sz * k.ey);
  o.fy = ca * k.ey + cb * (sz * k.ex - sx * k.ez);
  o.fz = ca * k.ez + cb * (sx * k.ey - sy * k.ex);
  const double cm = -2.0 * in.k_bend, ct = in.k_twist * psi;
  o.tix = cm * (2.0 * k.pix + k.pjx) + ct * k.ex;
  o.tiy = cm * (2.0 * k.piy + k.pjy) + ct * k.ey;
  o.tiz = cm * (2.0 * k.piz + k.pjz) + ct * k.ez;
  o.tjx = cm * (k.pix + 2.0 * k.pjx) - ct * k.ex;
  o.tjy = cm * (k.piy + 2.0 * k.pjy) - ct * k.ey;
  o.tjz = cm * (k.piz + 2.0 * k.pjz) - ct * k.ez;
  o.virial = -((in.dx * o.fx + in.dy * o.fy) + in.dz * o.fz);
  return o;
}

// The elastic energy (tension, bending, torsion) from the kinematics, the elongation delta and
// the twist angle psi, in the order of Eigen's squaredNorm() and dot() of 3-vectors.
__attribute__((always_inline)) inline double energy(const In in, const Kinematics k, double delta, double psi) {
  const double ii = (k.pix * k.pix + k.piy * k.piy) + k.piz * k.piz;
  const double ij = (k.pix * k.pjx + k.piy * k.pjy) + k.piz * k.pjz;
  const double jj = (k.pjx * k.pjx + k.pjy * k.pjy) + k.pjz * k.pjz;
  return (0.5 * in.k_axial * delta * delta + 2.0 * in.k_bend * (ii + ij + jj)) + 0.5 * in.k_twist * psi * psi;
}

}  // namespace beam_law

// Force and moments of one beam. Moment balance M_i + M_j + L e x F_j = 0 holds to round-off
// because the shear force is 6 E I / (l0 L) (phi_i + phi_j) x e with the current length L.
// Always inlined, so that a caller that does not read `energy` does not compute it.
// One beam's kinematics and stiffness as the plain numbers of the beam law.
inline beam_law::In beam_input(const BeamKinematics& k, const BeamStiffness& s) {
  const Vec3 d = k.xj - k.xi;
  auto q = [](const Quat& a) { return beam_law::Q{a.w(), a.x(), a.y(), a.z()}; };
  return {d.x(), d.y(), d.z(), q(k.qi), q(k.qj), q(k.frame0), s.l0, s.k_axial, s.k_bend, s.k_twist};
}

__attribute__((always_inline)) inline BeamResult cohesive_beam(const BeamKinematics& k, const BeamStiffness& s) {
  const beam_law::In in = beam_input(k, s);
  const beam_law::Kinematics kin = beam_law::kinematics(in);
  const beam_law::Out o = beam_law::forces(in, kin, beam_law::exact_twist(kin));
  BeamResult r;
  r.force_j = Vec3(o.fx, o.fy, o.fz);
  r.torque_i = Vec3(o.tix, o.tiy, o.tiz);
  r.torque_j = Vec3(o.tjx, o.tjy, o.tjz);
  r.virial = o.virial;
  r.energy = beam_law::energy(in, kin, o.delta, o.psi);
  return r;
}

// Beam stiffness coefficients for a beam of radius r and initial length l0 (see header).
inline BeamStiffness beam_stiffness(double E, double G, double beam_radius, double l0) {
  const beam_law::Stiffness k = beam_law::stiffness(E, G, beam_radius, l0);
  return {l0, k.k_axial, k.k_bend, k.k_twist};
}

// The beam triad at bonding: the shortest rotation taking the lab x axis onto the chord.
inline Quat beam_frame0(const Vec3& xi, const Vec3& xj) {
  return Quat::FromTwoVectors(Vec3::UnitX(), (xj - xi).normalized());
}

}  // namespace dem
