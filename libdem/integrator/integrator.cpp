#include "thermodem/integrator/integrator.hpp"

#include "thermodem/core/isa.hpp"

#include <algorithm>
#include <cmath>

namespace dem {
namespace {

// Cundall local damping of one acceleration component.
__attribute__((always_inline)) inline double damped(double a, double v, double lambda) {
  const double sign_v = (v > 0) - (v < 0);
  return a - lambda * std::fabs(a) * sign_v;
}

// Free-mask of one translation component: 0 where the motion is imposed.
__attribute__((always_inline)) inline double free_of(std::uint64_t fixed, int axis) {
  return (fixed >> axis) & 1u ? 0.0 : 1.0;
}

// Largest h^2 = |theta / 2|^2 [rad^2] that the half-angle polynomials cover: h <= 0.1 rad, a turn
// of 11.5 degrees in one step (a stable run turns by orders of magnitude less).
constexpr double kPolynomialMaxH2 = 0.01;

// cos h and sin h / (2 h), h = |theta| / 2, as even Taylor polynomials in h^2 to the h^10 term:
// the first omitted terms, h^12 / 12! and h^12 / (2 13!), are below 3e-21 for h <= 0.1, under a
// hundredth of the last bit. No square root, no library call: the lanes of a vector loop and the
// scalar code give the same bits.
__attribute__((always_inline)) inline void half_angle(double h2, double& c, double& s) {
  c = 1.0 + h2 * (-1.0 / 2 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320 + h2 * (-1.0 / 3628800)))));
  s = 0.5 * (1.0 + h2 * (-1.0 / 6 +
                         h2 * (1.0 / 120 + h2 * (-1.0 / 5040 + h2 * (1.0 / 362880 + h2 * (-1.0 / 39916800))))));
}

struct Q4 {
  double w, x, y, z;
};

// (c, s theta) * q, normalised: the Hamilton product and the normalisation in one fixed order.
__attribute__((always_inline)) inline Q4 turned(double c, double s, double tx, double ty, double tz, const Q4& q) {
  const double ax = s * tx, ay = s * ty, az = s * tz;
  const Q4 r{((c * q.w - ax * q.x) - ay * q.y) - az * q.z, ((c * q.x + ax * q.w) + ay * q.z) - az * q.y,
             ((c * q.y - ax * q.z) + ay * q.w) + az * q.x, ((c * q.z + ax * q.y) - ay * q.x) + az * q.w};
  const double n = std::sqrt(((r.w * r.w + r.x * r.x) + r.y * r.y) + r.z * r.z);
  return {r.w / n, r.x / n, r.y / n, r.z / n};
}

__attribute__((always_inline)) inline double half_angle_squared(double tx, double ty, double tz) {
  return 0.25 * ((tx * tx + ty * ty) + tz * tz);
}

// What the predict and correct loops read: the element arrays as plain pointers (through which
// the compiler vectorises), and the settings.
struct PredictArrays {
  double *px, *py, *pz, *vx, *vy, *vz, *wx, *wy, *wz, *qw, *qx, *qy, *qz;
  const double *fx, *fy, *fz, *tx, *ty, *tz, *mass, *inertia;
  const std::uint8_t* fixed;
  double dt, kick, drift_a, lambda;
};

// Elements per chunk: their rotation vectors are kept (in L1) for the scalar pass over the
// elements that turned too far for the polynomials.
constexpr std::ptrdiff_t kPredictChunk = 256;

// Elements [begin, end): kick and drift, vectorised across elements. An element whose rotation
// this step is beyond the polynomials' range keeps its orientation in the vector pass and is
// turned afterwards by rotate_by(), which takes the library's sine and cosine there.
__attribute__((always_inline)) inline void predict_range(const PredictArrays& a, std::ptrdiff_t begin,
                                                         std::ptrdiff_t end) {
  double *__restrict px = a.px, *__restrict py = a.py, *__restrict pz = a.pz;
  double *__restrict vx = a.vx, *__restrict vy = a.vy, *__restrict vz = a.vz;
  double *__restrict wx = a.wx, *__restrict wy = a.wy, *__restrict wz = a.wz;
  double *__restrict qw = a.qw, *__restrict qx = a.qx, *__restrict qy = a.qy, *__restrict qz = a.qz;
  const double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
  const double *__restrict tqx = a.tx, *__restrict tqy = a.ty, *__restrict tqz = a.tz;
  const double *__restrict mass = a.mass, *__restrict inertia = a.inertia;
  const std::uint8_t* __restrict fixed = a.fixed;
  const double dt = a.dt, kick = a.kick, drift_a = a.drift_a, lambda = a.lambda;
  // 64-bit staging of the 8-bit masks (as in the bond loop: one width in the vector loop).
  alignas(64) std::uint64_t chunk_fixed[kPredictChunk];
  alignas(64) double theta_x[kPredictChunk], theta_y[kPredictChunk], theta_z[kPredictChunk];
  for (std::ptrdiff_t c0 = begin; c0 < end; c0 += kPredictChunk) {
    const std::ptrdiff_t c1 = std::min(c0 + kPredictChunk, end);
    for (std::ptrdiff_t e = c0; e < c1; ++e) chunk_fixed[e - c0] = fixed[e];
    std::uint64_t outside = 0;
#pragma GCC ivdep
    for (std::ptrdiff_t e = c0; e < c1; ++e) {
      const std::uint64_t fix = chunk_fixed[e - c0];
      const double inv_m = 1.0 / mass[e], inv_I = 1.0 / inertia[e];
      const double ax = free_of(fix, 0) * damped(fx[e] * inv_m, vx[e], lambda);
      const double ay = free_of(fix, 1) * damped(fy[e] * inv_m, vy[e], lambda);
      const double az = free_of(fix, 2) * damped(fz[e] * inv_m, vz[e], lambda);
      px[e] += dt * vx[e] + drift_a * ax;
      py[e] += dt * vy[e] + drift_a * ay;
      pz[e] += dt * vz[e] + drift_a * az;
      vx[e] += kick * ax;
      vy[e] += kick * ay;
      vz[e] += kick * az;
      const double alx = damped(tqx[e] * inv_I, wx[e], lambda);
      const double aly = damped(tqy[e] * inv_I, wy[e], lambda);
      const double alz = damped(tqz[e] * inv_I, wz[e], lambda);
      const double tx = dt * wx[e] + drift_a * alx, ty = dt * wy[e] + drift_a * aly, tz = dt * wz[e] + drift_a * alz;
      theta_x[e - c0] = tx;
      theta_y[e - c0] = ty;
      theta_z[e - c0] = tz;
      wx[e] += kick * alx;
      wy[e] += kick * aly;
      wz[e] += kick * alz;
      const double h2 = half_angle_squared(tx, ty, tz);
      const bool in_range = h2 <= kPolynomialMaxH2;
      outside |= !in_range;
      double c, s;
      half_angle(h2, c, s);
      const Q4 q{qw[e], qx[e], qy[e], qz[e]};
      const Q4 r = turned(c, s, tx, ty, tz, q);
      qw[e] = in_range ? r.w : q.w;
      qx[e] = in_range ? r.x : q.x;
      qy[e] = in_range ? r.y : q.y;
      qz[e] = in_range ? r.z : q.z;
    }
    if (outside) {
      for (std::ptrdiff_t e = c0; e < c1; ++e) {
        const Vec3 theta(theta_x[e - c0], theta_y[e - c0], theta_z[e - c0]);
        if (half_angle_squared(theta.x(), theta.y(), theta.z()) <= kPolynomialMaxH2) continue;
        const Quat r = rotate_by(Quat(qw[e], qx[e], qy[e], qz[e]), theta);
        qw[e] = r.w();
        qx[e] = r.x();
        qy[e] = r.y();
        qz[e] = r.z();
      }
    }
  }
}

// The second half kick of elements [begin, end), vectorised across elements.
__attribute__((always_inline)) inline void correct_range(const PredictArrays& a, std::ptrdiff_t begin,
                                                         std::ptrdiff_t end) {
  double *__restrict vx = a.vx, *__restrict vy = a.vy, *__restrict vz = a.vz;
  double *__restrict wx = a.wx, *__restrict wy = a.wy, *__restrict wz = a.wz;
  const double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
  const double *__restrict tqx = a.tx, *__restrict tqy = a.ty, *__restrict tqz = a.tz;
  const double *__restrict mass = a.mass, *__restrict inertia = a.inertia;
  const std::uint8_t* __restrict fixed = a.fixed;
  const double half = a.kick, lambda = a.lambda;
  alignas(64) std::uint64_t chunk_fixed[kPredictChunk];
  for (std::ptrdiff_t c0 = begin; c0 < end; c0 += kPredictChunk) {
    const std::ptrdiff_t c1 = std::min(c0 + kPredictChunk, end);
    for (std::ptrdiff_t e = c0; e < c1; ++e) chunk_fixed[e - c0] = fixed[e];
#pragma GCC ivdep
    for (std::ptrdiff_t e = c0; e < c1; ++e) {
      const std::uint64_t fix = chunk_fixed[e - c0];
      const double inv_m = 1.0 / mass[e], inv_I = 1.0 / inertia[e];
      vx[e] += half * free_of(fix, 0) * damped(fx[e] * inv_m, vx[e], lambda);
      vy[e] += half * free_of(fix, 1) * damped(fy[e] * inv_m, vy[e], lambda);
      vz[e] += half * free_of(fix, 2) * damped(fz[e] * inv_m, vz[e], lambda);
      wx[e] += half * damped(tqx[e] * inv_I, wx[e], lambda);
      wy[e] += half * damped(tqy[e] * inv_I, wy[e], lambda);
      wz[e] += half * damped(tqz[e] * inv_I, wz[e], lambda);
    }
  }
}

// The two loops as IsaCopies' kernels (core/isa.hpp): one copy per instruction set, as for the
// bond loop (the same bits in each).
template <bool Correct>
struct RangeKernel {
  __attribute__((always_inline)) static void run(const PredictArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    if constexpr (Correct)
      correct_range(a, begin, end);
    else
      predict_range(a, begin, end);
  }
};

// Chunks of elements per member of the team: the members take them as they come (ThreadTeam::
// for_chunks), so that one the OS has descheduled leaves its share to the others.
constexpr std::ptrdiff_t kChunksPerMember = 8;

// Runs the loop over all elements in chunks shared among the threads (each element's update is
// its own, so the split changes no bit).
template <bool Correct>
void run(ElementStore& el, const IntegratorSettings& s, double kick, double drift_a, ThreadTeam& team, int threads) {
  const PredictArrays a{el.position.x.data(),         el.position.y.data(),         el.position.z.data(),
                        el.velocity.x.data(),         el.velocity.y.data(),         el.velocity.z.data(),
                        el.angular_velocity.x.data(), el.angular_velocity.y.data(), el.angular_velocity.z.data(),
                        el.orientation.w.data(),      el.orientation.x.data(),      el.orientation.y.data(),
                        el.orientation.z.data(),      el.force.x.data(),            el.force.y.data(),
                        el.force.z.data(),            el.torque.x.data(),           el.torque.y.data(),
                        el.torque.z.data(),           el.mass.data(),               el.inertia.data(),
                        el.fixed.data(),              s.time_step_s,                kick,
                        drift_a,                      s.local_damping};
  const auto range = IsaCopies<RangeKernel<Correct>, PredictArrays>::pick(chosen_isa());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
  const int nt = n >= kParallelMinimum ? threads : 1;
  const std::ptrdiff_t chunks = kChunksPerMember * nt;
  team.for_chunks(nt, static_cast<std::size_t>(chunks), [&](std::size_t c, int) {
    const auto k = static_cast<std::ptrdiff_t>(c);
    range(a, n * k / chunks, n * (k + 1) / chunks);
  });
}

}  // namespace

Quat rotate_by(const Quat& q, const Vec3& theta) {
  const double h2 = half_angle_squared(theta.x(), theta.y(), theta.z());
  double c, s;
  if (h2 <= kPolynomialMaxH2) {
    half_angle(h2, c, s);
  } else {
    const double angle = theta.norm();
    c = std::cos(0.5 * angle);
    s = std::sin(0.5 * angle) / angle;
  }
  const Q4 r = turned(c, s, theta.x(), theta.y(), theta.z(), {q.w(), q.x(), q.y(), q.z()});
  return Quat(r.w, r.x, r.y, r.z);
}

void integrate_predict(ElementStore& el, const IntegratorSettings& s, ThreadTeam& team, int threads) {
  const double dt = s.time_step_s;
  const bool tw = s.scheme == Scheme::tchamwa_wielgosz;
  // Position weight of the acceleration, and the velocity kick, of this part of the step.
  const double kick = tw ? dt : 0.5 * dt;
  const double drift_a = tw ? s.phi * dt * dt : 0.5 * dt * dt;
  run<false>(el, s, kick, drift_a, team, threads);
}

void integrate_predict(ElementStore& el, const IntegratorSettings& s, int threads) {
  ThreadTeam team;
  integrate_predict(el, s, team, threads);
}

void integrate_correct(ElementStore& el, const IntegratorSettings& s, ThreadTeam& team, int threads) {
  if (s.scheme == Scheme::tchamwa_wielgosz) return;
  run<true>(el, s, 0.5 * s.time_step_s, 0.0, team, threads);
}

void integrate_correct(ElementStore& el, const IntegratorSettings& s, int threads) {
  ThreadTeam team;
  integrate_correct(el, s, team, threads);
}

}  // namespace dem
