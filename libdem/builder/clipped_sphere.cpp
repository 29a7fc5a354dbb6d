// The exact volume of a sphere clipped to an axis-aligned box (clipped_sphere_volume, see
// inclusions.hpp): closed forms when at most one axis cuts it, else a Gauss-Legendre quadrature.
#include "thermodem/builder/inclusions.hpp"

#include "thermodem/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dem {
namespace {

// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
struct GaussLegendre {
  static constexpr int kN = 20;
  std::array<double, kN> s{};
  std::array<double, kN> w{};
  GaussLegendre() {
    for (int i = 0; i < kN; ++i) {
      double x = std::cos(kPi * (i + 0.75) / (kN + 0.5));
      double dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = x;
        for (int k = 2; k <= kN; ++k) {
          const double p2 = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = kN * (x * p1 - p0) / (x * x - 1);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      s[i] = 0.5 * (1 + x);
      w[i] = 1.0 / ((1 - x * x) * dp * dp);  // 2 / ((1 - x^2) P'^2), halved for [0, 1]
    }
  }
};

const GaussLegendre& gauss_legendre() {
  static const GaussLegendre gl;
  return gl;
}

// Area of the disk of radius rho (centred at the origin) in the half-plane {y >= u}.
double half_plane_area(double u, double rho) {
  if (u >= rho) return 0;
  if (u <= -rho) return kPi * rho * rho;
  const double t = std::clamp(u / rho, -1.0, 1.0);
  return rho * rho * std::acos(t) - u * std::sqrt(std::max(0.0, rho * rho - u * u));
}

// Area of the disk of radius rho in the quadrant {y >= u, z >= v}.
double quadrant_area(double u, double v, double rho) {
  if (u >= rho || v >= rho) return 0;
  if (u <= -rho) return half_plane_area(v, rho);
  if (v <= -rho) return half_plane_area(u, rho);
  if (u < 0) return half_plane_area(v, rho) - quadrant_area(-u, v, rho);
  if (v < 0) return half_plane_area(u, rho) - quadrant_area(u, -v, rho);
  const double rr = rho * rho;
  if (u * u + v * v >= rr) return 0;
  // integral over y in [u, ymax] of (sqrt(rho^2 - y^2) - v)
  const auto prim = [&](double y) {
    const double t = std::clamp(y / rho, -1.0, 1.0);
    return 0.5 * (y * std::sqrt(std::max(0.0, rr - y * y)) + rr * std::asin(t)) - v * y;
  };
  const double ymax = std::sqrt(rr - v * v);
  return std::max(0.0, prim(ymax) - prim(u));
}

// Volume of the ball of radius r (centred at 0) in the slab lo <= x <= hi, |lo|, |hi| <= r.
double slab_volume(double lo, double hi, double r) {
  const auto prim = [r](double x) { return kPi * (r * r * x - x * x * x / 3.0); };
  return hi > lo ? prim(hi) - prim(lo) : 0.0;
}

}  // namespace

double clipped_sphere_volume(const Vec3& centre, double r, const Vec3& box_min,
                             const Vec3& box_max) {
  if (!(r > 0)) return 0;
  // Box relative to the centre; sides farther than r do not cut the sphere.
  double lo[3], hi[3];
  int cuts[3];
  int cut_axes = 0;
  for (int a = 0; a < 3; ++a) {
    lo[a] = box_min[a] - centre[a];
    hi[a] = box_max[a] - centre[a];
    if (lo[a] >= r || hi[a] <= -r || hi[a] <= lo[a]) return 0;
    cuts[a] = (lo[a] > -r) + (hi[a] < r);
    cut_axes += cuts[a] > 0;
  }
  if (cut_axes == 0) return sphere_volume(r);
  if (cut_axes == 1) {
    for (int a = 0; a < 3; ++a)
      if (cuts[a] > 0) return slab_volume(std::max(lo[a], -r), std::min(hi[a], r), r);
  }
  // Outer axis p: the one cut by the most planes (its cuts only bound the integral); the
  // integrand is the area of the disk of radius sqrt(r^2 - x^2) in the rectangle of the two
  // other axes, exact.
  int p = 0;
  for (int a = 1; a < 3; ++a)
    if (cuts[a] > cuts[p]) p = a;
  const int q1 = (p + 1) % 3, q2 = (p + 2) % 3;
  const double inf = std::numeric_limits<double>::infinity();
  const double a1 = lo[q1] > -r ? lo[q1] : -inf, b1 = hi[q1] < r ? hi[q1] : inf;
  const double a2 = lo[q2] > -r ? lo[q2] : -inf, b2 = hi[q2] < r ? hi[q2] : inf;
  // Area of the disk of radius rho in the rectangle of the inner axes, exact.
  const auto area = [&](double rho) {
    return quadrant_area(a1, a2, rho) - quadrant_area(b1, a2, rho) -
           quadrant_area(a1, b2, rho) + quadrant_area(b1, b2, rho);
  };
  const double x0 = std::max(lo[p], -r), x1 = std::min(hi[p], r);

  // The integral runs over theta = acos(x / r) (x = r cos theta, disk radius r sin theta):
  // the square-root branch points of sqrt(r^2 - x^2) at x = +-r disappear, and the area
  // is piecewise analytic in theta. Kinks: where the disk radius equals the distance to a
  // side or to a corner of the rectangle.
  double knots[2 + 2 * 8];
  int nk = 0;
  const auto theta_of = [r](double x) { return std::acos(std::clamp(x / r, -1.0, 1.0)); };
  const double t0 = theta_of(x1), t1 = theta_of(x0);  // t0 <= t1
  knots[nk++] = t0;
  knots[nk++] = t1;
  const auto add_radius = [&](double rho0) {
    if (!(rho0 < r)) return;
    const double t = std::asin(rho0 / r);
    for (double k : {t, kPi - t})
      if (k > t0 && k < t1) knots[nk++] = k;
  };
  const double s1[2] = {a1, b1}, s2[2] = {a2, b2};
  for (double d : s1)
    if (std::isfinite(d)) add_radius(std::abs(d));
  for (double d : s2)
    if (std::isfinite(d)) add_radius(std::abs(d));
  for (double d1 : s1)
    for (double d2 : s2)
      if (std::isfinite(d1) && std::isfinite(d2)) add_radius(std::hypot(d1, d2));
  std::sort(knots, knots + nk);

  // Each piece with theta = u + (v - u) (3 s^2 - 2 s^3): the (theta - theta_k)^(3/2)
  // behaviour of the area at a kink becomes analytic in s, so Gauss-Legendre converges fast.
  const GaussLegendre& gl = gauss_legendre();
  double volume = 0;
  for (int k = 0; k + 1 < nk; ++k) {
    const double u = knots[k], v = knots[k + 1];
    if (!(v > u)) continue;
    double sum = 0;
    for (int i = 0; i < GaussLegendre::kN; ++i) {
      const double s = gl.s[i];
      const double t = u + (v - u) * s * s * (3 - 2 * s);
      const double sin_t = std::sin(t);
      sum += gl.w[i] * 6 * s * (1 - s) * area(r * sin_t) * r * sin_t;
    }
    volume += (v - u) * sum;
  }
  return volume;
}

}  // namespace dem
