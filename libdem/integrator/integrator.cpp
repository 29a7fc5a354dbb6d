#include "integrator/integrator.hpp"

#include <cmath>

namespace dem {
namespace {

// Cundall local damping of one acceleration component.
inline double damped(double a, double v, double lambda) {
  const double sign_v = (v > 0) - (v < 0);
  return a - lambda * std::fabs(a) * sign_v;
}

// Free-mask of one translation component: 0 where the motion is imposed.
inline double free_of(std::uint8_t fixed, int axis) { return (fixed >> axis) & 1u ? 0.0 : 1.0; }

}  // namespace

Quat rotate_by(const Quat& q, const Vec3& theta) {
  const double angle = theta.norm();
  Quat dq;
  if (angle < 1e-12) {
    // exp(theta/2) to second order; the normalisation below removes the residual.
    dq = Quat(1.0 - angle * angle / 8.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
  } else {
    const double s = std::sin(0.5 * angle) / angle;
    dq = Quat(std::cos(0.5 * angle), s * theta.x(), s * theta.y(), s * theta.z());
  }
  Quat r = dq * q;
  r.normalize();
  return r;
}

void integrate_predict(ElementStore& el, const IntegratorSettings& s, int threads) {
  const double dt = s.time_step_s;
  const double lambda = s.local_damping;
  const bool tw = s.scheme == Scheme::tchamwa_wielgosz;
  // Position weight of the acceleration, and the velocity kick, of this part of the step.
  const double kick = tw ? dt : 0.5 * dt;
  const double drift_a = tw ? s.phi * dt * dt : 0.5 * dt * dt;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n >= kParallelMinimum)
  for (std::ptrdiff_t e = 0; e < n; ++e) {
    const double inv_m = 1.0 / el.mass[e];
    const double inv_I = 1.0 / el.inertia[e];
    double* pos[3] = {&el.position.x[e], &el.position.y[e], &el.position.z[e]};
    double* vel[3] = {&el.velocity.x[e], &el.velocity.y[e], &el.velocity.z[e]};
    const double f[3] = {el.force.x[e], el.force.y[e], el.force.z[e]};
    for (int c = 0; c < 3; ++c) {
      const double a = free_of(el.fixed[e], c) * damped(f[c] * inv_m, *vel[c], lambda);
      *pos[c] += dt * *vel[c] + drift_a * a;
      *vel[c] += kick * a;
    }
    Vec3 w = el.angular_velocity.get(e);
    Vec3 alpha(damped(el.torque.x[e] * inv_I, w.x(), lambda),
               damped(el.torque.y[e] * inv_I, w.y(), lambda),
               damped(el.torque.z[e] * inv_I, w.z(), lambda));
    const Vec3 theta = dt * w + drift_a * alpha;
    el.angular_velocity.set(e, w + kick * alpha);
    el.orientation.set(e, rotate_by(el.orientation.get(e), theta));
  }
}

void integrate_correct(ElementStore& el, const IntegratorSettings& s, int threads) {
  if (s.scheme == Scheme::tchamwa_wielgosz) return;
  const double half = 0.5 * s.time_step_s;
  const double lambda = s.local_damping;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n >= kParallelMinimum)
  for (std::ptrdiff_t e = 0; e < n; ++e) {
    const double inv_m = 1.0 / el.mass[e];
    const double inv_I = 1.0 / el.inertia[e];
    const std::uint8_t fixed = el.fixed[e];
    el.velocity.x[e] += half * free_of(fixed, 0) * damped(el.force.x[e] * inv_m, el.velocity.x[e], lambda);
    el.velocity.y[e] += half * free_of(fixed, 1) * damped(el.force.y[e] * inv_m, el.velocity.y[e], lambda);
    el.velocity.z[e] += half * free_of(fixed, 2) * damped(el.force.z[e] * inv_m, el.velocity.z[e], lambda);
    el.angular_velocity.x[e] += half * damped(el.torque.x[e] * inv_I, el.angular_velocity.x[e], lambda);
    el.angular_velocity.y[e] += half * damped(el.torque.y[e] * inv_I, el.angular_velocity.y[e], lambda);
    el.angular_velocity.z[e] += half * damped(el.torque.z[e] * inv_I, el.angular_velocity.z[e], lambda);
  }
}

}  // namespace dem
