// One cohesive beam against the textbook: axial, cantilever, torsion, balance, rigid motion.
#include "thermodem/bonds/cohesive_beam.hpp"
#include "thermodem/integrator/integrator.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace dem;

namespace {

constexpr double kE = 5.2e12;   // E_mu [Pa]
constexpr double kNu = 0.3;
constexpr double kL = 1e-4;     // beam length [m]
constexpr double kR = 5e-6;     // beam radius [m]

BeamStiffness beam() { return beam_stiffness(kE, kE / (2 * (1 + kNu)), kR, kL); }
double EI() { return kE * dem::kPi * std::pow(kR, 4) / 4; }

// Beam along x from the origin, end j displaced by u and turned by rotation vector theta_j.
BeamResult along_x(const Vec3& u, const Vec3& theta_j = Vec3::Zero(), const Vec3& theta_i = Vec3::Zero()) {
  const Vec3 xi = Vec3::Zero(), xj0(kL, 0, 0);
  BeamKinematics k{xi, xj0 + u, rotate_by(Quat::Identity(), theta_i), rotate_by(Quat::Identity(), theta_j),
                   beam_frame0(xi, xj0)};
  return cohesive_beam(k, beam());
}

}  // namespace

TEST_CASE("axial stiffness is E S / L", "[beam]") {
  const double delta = 1e-4 * kL;
  const BeamResult r = along_x(Vec3(delta, 0, 0));
  const double expected = kE * dem::kPi * kR * kR / kL * delta;
  CHECK(r.force_j.x() == Approx(-expected).epsilon(1e-3));  // first-order in strain 1e-4
  CHECK(std::abs(r.force_j.y()) < 1e-12 * expected);
  CHECK(r.torque_j.norm() < 1e-12 * expected * kL);
  CHECK(r.virial == Approx(expected * (kL + delta)).epsilon(1e-9));  // r . f_i, tension positive
  const BeamResult c = along_x(Vec3(-delta, 0, 0));
  CHECK(c.force_j.x() == Approx(expected).epsilon(1e-3));
}

TEST_CASE("cantilever tip deflection F L^3/(3EI) and rotation F L^2/(2EI)", "[beam]") {
  // End i clamped; a tip force F along y on j. Solve the beam's statics for the tip
  // deflection v and rotation theta by Newton iterations on the evaluator itself.
  for (const Vec3 dir : {Vec3::UnitY(), Vec3::UnitZ()}) {
    const Vec3 axis = Vec3::UnitX().cross(dir);  // rotation axis that tilts x toward dir
    const double F = 1e-3 * 3 * EI() / (kL * kL);  // tip deflection 1e-3 L: small rotations
    auto residual = [&](double v, double th) {
      const BeamResult r = along_x(v * dir, th * axis);
      return Eigen::Vector2d(r.force_j.dot(dir) + F, r.torque_j.dot(axis) / kL);
    };
    Eigen::Vector2d x(0, 0);
    for (int it = 0; it < 20; ++it) {
      const Eigen::Vector2d r0 = residual(x[0], x[1]);
      Eigen::Matrix2d J;
      const double hv = 1e-9 * kL, ht = 1e-9;
      J.col(0) = (residual(x[0] + hv, x[1]) - r0) / hv;
      J.col(1) = (residual(x[0], x[1] + ht) - r0) / ht;
      x -= J.partialPivLu().solve(r0);
    }
    CHECK(x[0] == Approx(F * kL * kL * kL / (3 * EI())).epsilon(0.01));
    CHECK(x[1] == Approx(F * kL * kL / (2 * EI())).epsilon(0.01));
  }
}

TEST_CASE("single end rotation reproduces the beam stiffness rows 6 4 2 EI/L^2", "[beam]") {
  const double th = 1e-5;
  const BeamResult r = along_x(Vec3::Zero(), th * Vec3::UnitZ());
  CHECK(r.force_j.y() == Approx(6 * EI() / (kL * kL) * th).epsilon(1e-6));
  CHECK(r.torque_j.z() == Approx(-4 * EI() / kL * th).epsilon(1e-6));
  CHECK(r.torque_i.z() == Approx(-2 * EI() / kL * th).epsilon(1e-6));
}

TEST_CASE("torsion stiffness is G J / L with G = E / (2 (1 + nu))", "[beam]") {
  const double psi = 1e-4;
  const BeamResult r = along_x(Vec3::Zero(), psi * Vec3::UnitX());
  const double GJ = kE / (2 * (1 + kNu)) * dem::kPi * std::pow(kR, 4) / 2;
  CHECK(r.torque_j.x() == Approx(-GJ / kL * psi).epsilon(1e-6));
  CHECK(r.torque_i.x() == Approx(GJ / kL * psi).epsilon(1e-6));
  CHECK(r.force_j.norm() < 1e-9 * GJ / kL / kL * psi);
}

TEST_CASE("action equals reaction and moments balance to round-off", "[beam]") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);  // test data only: any distribution will do
  for (int t = 0; t < 200; ++t) {
    const Vec3 u = 1e-3 * kL * Vec3(n01(rng), n01(rng), n01(rng));
    const Vec3 ti = 1e-3 * Vec3(n01(rng), n01(rng), n01(rng));
    const Vec3 tj = 1e-3 * Vec3(n01(rng), n01(rng), n01(rng));
    const BeamResult r = along_x(u, tj, ti);
    const Vec3 d = Vec3(kL, 0, 0) + u;
    // Moments about i: torques of both ends plus the arm of the force on j.
    const Vec3 balance = r.torque_i + r.torque_j + d.cross(r.force_j);
    const double scale = r.torque_i.norm() + r.torque_j.norm() + d.norm() * r.force_j.norm();
    CHECK(balance.norm() <= 1e-12 * scale);
  }
}

TEST_CASE("a large rigid rotation of a bonded pair produces no force", "[beam]") {
  const Vec3 xi(1e-4, -2e-4, 3e-4), xj = xi + Vec3(0.6, -0.3, 0.74).normalized() * kL;
  const Quat f0 = beam_frame0(xi, xj);
  const BeamStiffness s = beam_stiffness(kE, kE / 2.6, kR, (xj - xi).norm());
  for (double angle : {0.3, 1.5, 3.0}) {
    const Quat R(Eigen::AngleAxisd(angle, Vec3(1, 2, -0.5).normalized()));
    const Vec3 c(2e-4, 1e-4, 0);  // rotation about an arbitrary point
    BeamKinematics k{c + R * (xi - c), c + R * (xj - c), R, R, f0};
    const BeamResult r = cohesive_beam(k, s);
    // Against the force of a 1e-9 relative stretch: round-off level.
    const double f_scale = s.k_axial * 1e-9 * kL;
    CHECK(r.force_j.norm() < f_scale);
    CHECK(r.torque_i.norm() < f_scale * kL);
    CHECK(r.torque_j.norm() < f_scale * kL);
  }
}

TEST_CASE("the twist angle polynomial agrees with 2 atan2 to the last bits", "[beam]") {
  for (double t : {0.0, 1e-12, -3e-7, 1e-4, -2.5e-3, 0.01, -0.0377, 0.0499, 0.05, -0.05}) {
    const double x = 0.9, y = t * x;
    CHECK(dem::twist_angle(y, x) == Approx(2.0 * std::atan2(y, x)).epsilon(4e-16).margin(1e-300));
  }
  // Outside the polynomial's range, and the 0/0 of a half-turn swing: std::atan2 itself.
  CHECK(dem::twist_angle(0.3, 0.5) == 2.0 * std::atan2(0.3, 0.5));
  CHECK(dem::twist_angle(0.0, 0.0) == 0.0);
  CHECK(dem::twist_angle(1.0, 0.0) == Approx(dem::kPi).epsilon(1e-15));
}
