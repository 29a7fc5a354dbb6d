// Time integration: a free spinning element, energy without drift, thread independence,
// the critical time step, Tchamwa-Wielgosz damping.
#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace dem;
using dem::testing::same_bits;

namespace {

SampleGeometry single_element() {
  SampleGeometry g;
  g.position.push_back(Vec3::Zero());
  g.radius.push_back(5e-5);
  g.phase.push_back(Phase::matrix);
  return g;
}

// Gives every element a small random velocity and spin (deterministic).
void perturb(Engine& engine, double speed, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return (static_cast<double>(rng() >> 11) * 0x1.0p-53) * 2.0 - 1.0; };
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    el.velocity.set(e, speed * Vec3(u(), u(), u()));
    el.angular_velocity.set(e, speed / el.radius[e] * Vec3(u(), u(), u()));
  }
}

}  // namespace

TEST_CASE("a free spinning element keeps a unit quaternion and its angular momentum", "[integrator]") {
  EngineSettings s;
  s.integrator.time_step_s = 1e-6;
  Engine engine(single_element(), {testing::glass()}, s);
  const Vec3 w(300.0, -200.0, 500.0);  // rad/s
  engine.mutable_elements().angular_velocity.set(0, w);
  const std::size_t steps = 10000;
  engine.iterate(steps);
  const ElementStore& el = engine.elements();
  const Quat q = el.orientation.get(0);
  CHECK(std::abs(q.norm() - 1.0) < 1e-14);
  CHECK((el.angular_velocity.get(0) - w).norm() == 0.0);  // no torque: exactly constant
  // Constant spin: the orientation is the rotation by w t (here t = 10 ms, about 6 turns).
  const double t = steps * s.integrator.time_step_s;
  const Quat exact(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
  CHECK(q.angularDistance(exact) < 1e-9);
}

TEST_CASE("the engine refuses a time step above the critical one", "[integrator]") {
  const SampleGeometry g = testing::cubic_lattice(3, 1e-4);
  EngineSettings s;
  Engine ok(g, {testing::glass()}, s);
  const double dt_crit = ok.critical().dt_s;
  CHECK(ok.time_step() == dt_crit);
  // eq. (10)-(12) by hand for the axial mode of a nearest-neighbour bond.
  const double m = 2570 * 4.0 / 3.0 * dem::kPi * std::pow(0.5e-4, 3);
  const double K = 5.2e12 * dem::kPi * std::pow(0.1 * 0.5e-4, 2) / 1e-4;
  CHECK(ok.critical().axial_s == Approx(std::sqrt(0.5 * m / K)).epsilon(1e-12));
  s.integrator.time_step_s = 1.01 * dt_crit;
  CHECK_THROWS_WITH(Engine(g, {testing::glass()}, s), Catch::Contains("exceeds the critical time step"));
  s.integrator.time_step_s = 0;
  s.safety_factor_k = 6.0;
  CHECK_THROWS_WITH(Engine(g, {testing::glass()}, s), Catch::Contains("2 pi"));
}

TEST_CASE("an undamped bonded sample oscillates without energy drift", "[integrator]") {
  const SampleGeometry g = testing::cubic_lattice(5, 1e-4);
  EngineSettings s;
  Engine engine(g, {testing::glass()}, s);
  perturb(engine, 1e-3, 3);
  const double E0 = engine.kinetic_energy() + engine.elastic_energy();
  double lo = E0, hi = E0;
  double first_half = 0, second_half = 0;
  const int steps = 10000;
  for (int k = 0; k < steps; ++k) {
    engine.iterate();
    const double E = engine.kinetic_energy() + engine.elastic_energy();
    lo = std::min(lo, E);
    hi = std::max(hi, E);
    (k < steps / 2 ? first_half : second_half) += E;
  }
  INFO("relative energy band " << (hi - lo) / E0 << ", drift " << (second_half - first_half) / (0.5 * steps) / E0);
  // Velocity Verlet conserves a shadow energy; the true one oscillates by O((omega dt)^2),
  // omega dt <= 2 / k * sqrt(coordination) here, about 1 % at most.
  CHECK((hi - lo) / E0 < 1e-2);                                     // bounded oscillation
  CHECK(std::abs(second_half - first_half) / (0.5 * steps) / E0 < 2e-4);  // no drift
}

TEST_CASE("Tchamwa-Wielgosz with phi = 1 follows the Stormer-Verlet trajectory and phi > 1 dissipates", "[integrator]") {
  const SampleGeometry g = testing::cubic_lattice(4, 1e-4);
  EngineSettings vv;
  Engine a(g, {testing::glass()}, vv);
  EngineSettings tw = vv;
  tw.integrator.scheme = Scheme::tchamwa_wielgosz;
  Engine b(g, {testing::glass()}, tw);
  perturb(a, 1e-3, 5);
  perturb(b, 1e-3, 5);
  // Same start: TW velocity is the VV half-step velocity v + dt/2 a (zero forces at start).
  a.iterate(500);
  b.iterate(500);
  double dx = 0;
  for (std::size_t e = 0; e < g.size(); ++e)
    dx = std::max(dx, (a.elements().position.get(e) - b.elements().position.get(e)).norm());
  CHECK(dx < 1e-18);  // positions agree to round-off (sample size 4e-4 m)

  tw.integrator.phi = 1.1;
  Engine c(g, {testing::glass()}, tw);
  perturb(c, 1e-3, 5);
  const double E0 = c.kinetic_energy();
  c.iterate(5000);
  CHECK(c.kinetic_energy() + c.elastic_energy() < 0.5 * E0);
}

TEST_CASE("results are bit-identical with 1 and 2 threads", "[integrator][determinism]") {
  // 17^3 = 4913 elements and 44,000 bonds: above kParallelMinimum, so both loops split.
  const SampleGeometry g = testing::cubic_lattice(17, 1e-4);
  auto run = [&](int threads) {
    EngineSettings s;
    s.threads = threads;
    Engine e(g, {testing::glass()}, s);
    perturb(e, 1e-3, 11);
    e.set_temperature(400.0);
    e.iterate(300);
    return e.elements();
  };
  const ElementStore one = run(1), two = run(2);
  CHECK(one.position.x == two.position.x);
  CHECK(one.position.y == two.position.y);
  CHECK(one.position.z == two.position.z);
  CHECK(one.orientation.w == two.orientation.w);
  CHECK(one.angular_velocity.x == two.angular_velocity.x);
  CHECK(one.force.z == two.force.z);
}

namespace {

// exp(theta / 2) q in long double, normalised: the reference for rotate_by.
Quat turned_exactly(const Quat& q, const Vec3& theta) {
  const long double tx = theta.x(), ty = theta.y(), tz = theta.z();
  const long double angle = std::sqrt(tx * tx + ty * ty + tz * tz);
  const long double c = std::cos(angle / 2), s = angle > 0 ? std::sin(angle / 2) / angle : 0.5L;
  const long double ax = s * tx, ay = s * ty, az = s * tz;
  const long double w = c * q.w() - ax * q.x() - ay * q.y() - az * q.z();
  const long double x = c * q.x() + ax * q.w() + ay * q.z() - az * q.y();
  const long double y = c * q.y() - ax * q.z() + ay * q.w() + az * q.x();
  const long double z = c * q.z() + ax * q.y() - ay * q.x() + az * q.w();
  const long double n = std::sqrt(w * w + x * x + y * y + z * z);
  return Quat(static_cast<double>(w / n), static_cast<double>(x / n), static_cast<double>(y / n),
              static_cast<double>(z / n));
}

// Cundall local damping of one acceleration component, as the integrator applies it.
double damped_reference(double a, double v, double lambda) { return a - lambda * std::fabs(a) * ((v > 0) - (v < 0)); }

}  // namespace

TEST_CASE("rotate_by turns by exp(theta / 2) to within a few last bits, in and beyond its polynomial range",
          "[integrator]") {
  // The polynomials cover |theta| <= 0.2 rad; beyond that rotate_by takes the library's sine
  // and cosine. Either way the result is a product, a sum of four and a normalisation: about
  // ten roundings of numbers below 1, so within 10 x 2^-53 = 1.1e-15 of the exact turn.
  const Quat q = Quat(0.3, -0.5, 0.7, 0.4).normalized();
  const Vec3 axes[] = {Vec3(1, 0, 0), Vec3(0, 0, -1), Vec3(1, 2, -3).normalized(), Vec3(-0.2, 0.9, 0.4).normalized()};
  for (const double angle : {0.0, 1e-15, 1e-9, 1e-5, 3e-3, 0.05, 0.1999, 0.2, 0.2001, 0.5, 1.0, 3.0}) {
    for (const Vec3& axis : axes) {
      const Quat r = rotate_by(q, angle * axis), exact = turned_exactly(q, angle * axis);
      INFO("angle " << angle << " rad, axis " << axis.transpose());
      CHECK(std::abs(r.norm() - 1.0) < 1.1e-15);
      CHECK((r.coeffs() - exact.coeffs()).cwiseAbs().maxCoeff() < 1.1e-15);
    }
  }
}

TEST_CASE("the vectorised predict and correct give the scalar update's bits in every lane, beyond the polynomial's range too",
          "[integrator][determinism]") {
  // 3,000 elements (above kParallelMinimum, so two threads split them), random state and loads,
  // random imposed components, and one element in 97 spinning beyond the half-angle polynomials'
  // range (the scalar pass after the vector loop turns those).
  const std::size_t n = 3000;
  ElementStore el;
  el.resize(n);
  std::mt19937_64 rng(5);
  auto u = [&] { return (static_cast<double>(rng() >> 11) * 0x1.0p-53) * 2.0 - 1.0; };
  for (std::size_t e = 0; e < n; ++e) {
    el.position.set(e, 1e-3 * Vec3(u(), u(), u()));
    el.velocity.set(e, 1e-2 * Vec3(u(), u(), u()));
    el.angular_velocity.set(e, (e % 97 == 3 ? 3e5 : 1e2) * Vec3(u(), u(), u()));
    el.orientation.set(e, Quat(u(), u(), u(), u()).normalized());
    el.force.set(e, 1e-3 * Vec3(u(), u(), u()));
    el.torque.set(e, 1e-8 * Vec3(u(), u(), u()));
    el.mass[e] = 1e-9 * (1.5 + u());
    el.inertia[e] = 1e-18 * (1.5 + u());
    el.fixed[e] = static_cast<std::uint8_t>(rng() % 8);
  }
  IntegratorSettings s;
  s.time_step_s = 1e-6;
  s.local_damping = 0.3;
  // The update of one element spelled out, one component at a time, with rotate_by.
  ElementStore ref = el;
  int beyond = 0;
  for (std::size_t e = 0; e < n; ++e) {
    const double dt = s.time_step_s, kick = 0.5 * dt, drift_a = 0.5 * dt * dt, lambda = s.local_damping;
    auto damped = [lambda](double a, double v) { return damped_reference(a, v, lambda); };
    double* x[3] = {&ref.position.x[e], &ref.position.y[e], &ref.position.z[e]};
    double* v[3] = {&ref.velocity.x[e], &ref.velocity.y[e], &ref.velocity.z[e]};
    double* w[3] = {&ref.angular_velocity.x[e], &ref.angular_velocity.y[e], &ref.angular_velocity.z[e]};
    const double f[3] = {ref.force.x[e], ref.force.y[e], ref.force.z[e]};
    const double t[3] = {ref.torque.x[e], ref.torque.y[e], ref.torque.z[e]};
    Vec3 theta;
    for (int c = 0; c < 3; ++c) {
      const double a = ((ref.fixed[e] >> c) & 1u ? 0.0 : 1.0) * damped(f[c] * (1.0 / ref.mass[e]), *v[c]);
      *x[c] += dt * *v[c] + drift_a * a;
      *v[c] += kick * a;
      const double alpha = damped(t[c] * (1.0 / ref.inertia[e]), *w[c]);
      theta[c] = dt * *w[c] + drift_a * alpha;
      *w[c] += kick * alpha;
    }
    beyond += theta.norm() > 0.2;
    ref.orientation.set(e, rotate_by(ref.orientation.get(e), theta));
  }
  REQUIRE(beyond >= 20);
  for (const int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    ElementStore out = el;
    integrate_predict(out, s, threads);
    CHECK(same_bits(out.position.x, ref.position.x));
    CHECK(same_bits(out.position.z, ref.position.z));
    CHECK(same_bits(out.velocity.y, ref.velocity.y));
    CHECK(same_bits(out.angular_velocity.x, ref.angular_velocity.x));
    CHECK(same_bits(out.orientation.w, ref.orientation.w));
    CHECK(same_bits(out.orientation.x, ref.orientation.x));
    CHECK(same_bits(out.orientation.y, ref.orientation.y));
    CHECK(same_bits(out.orientation.z, ref.orientation.z));
    // The second half kick, vectorised the same way, against the same update spelled out.
    ElementStore kicked = ref;
    for (std::size_t e = 0; e < n; ++e) {
      const double half = 0.5 * s.time_step_s, lambda = s.local_damping;
      auto damped = [lambda](double a, double v) { return damped_reference(a, v, lambda); };
      double* v[3] = {&kicked.velocity.x[e], &kicked.velocity.y[e], &kicked.velocity.z[e]};
      double* w[3] = {&kicked.angular_velocity.x[e], &kicked.angular_velocity.y[e], &kicked.angular_velocity.z[e]};
      const double f[3] = {kicked.force.x[e], kicked.force.y[e], kicked.force.z[e]};
      const double t[3] = {kicked.torque.x[e], kicked.torque.y[e], kicked.torque.z[e]};
      for (int c = 0; c < 3; ++c) {
        *v[c] += half * ((kicked.fixed[e] >> c) & 1u ? 0.0 : 1.0) * damped(f[c] * (1.0 / kicked.mass[e]), *v[c]);
        *w[c] += half * damped(t[c] * (1.0 / kicked.inertia[e]), *w[c]);
      }
    }
    integrate_correct(out, s, threads);
    CHECK(same_bits(out.velocity.x, kicked.velocity.x));
    CHECK(same_bits(out.velocity.z, kicked.velocity.z));
    CHECK(same_bits(out.angular_velocity.y, kicked.angular_velocity.y));
  }
}
