// Time integration: a free spinning element, energy without drift, thread independence,
// the critical time step, Tchamwa-Wielgosz damping.
#include "engine/engine.hpp"
#include "support/lattice.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace dem;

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
  const double m = 2570 * 4.0 / 3.0 * M_PI * std::pow(0.5e-4, 3);
  const double K = 5.2e12 * M_PI * std::pow(0.1 * 0.5e-4, 2) / 1e-4;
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
