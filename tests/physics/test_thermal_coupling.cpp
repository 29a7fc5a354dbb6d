// The temperature field's coupling to the mechanics (Engine::set_temperature_field()): each
// bond's free length follows the mean of its ends' temperatures. A uniform field is the uniform
// temperature bit for bit; a linear field leaves a free body without stress; a bar held at its
// ends carries the stress E alpha (T_mean - T0) of the field's mean.
#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/static/static_solver.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace dem;
using dem::testing::same_bits;

namespace {

constexpr double kSpacing = 1e-4;

// The 6^3 lattice with a 2^3 inclusion core (series interface beams), its elements moved by up
// to 1e-3 of the spacing and turned by up to 1e-3 rad: every bond loaded, both kinds of lanes.
Engine shaken_two_phase(int threads) {
  SampleGeometry g = testing::cubic_lattice(6, kSpacing);
  for (std::size_t e = 0; e < g.size(); ++e) {
    const Vec3 c = g.position[e] / kSpacing;
    if (c.minCoeff() > 2 && c.maxCoeff() < 4) g.phase[e] = Phase::inclusion;
  }
  Material inclusion = testing::glass();
  inclusion.E_mu_Pa = 2.5e13;
  inclusion.alpha_mu_per_K = 7.6e-6;
  EngineSettings s;
  s.threads = threads;
  Engine engine(g, {testing::glass(), inclusion}, s);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    el.position.set(e, el.position.get(e) + 1e-3 * kSpacing * Vec3(u(rng), u(rng), u(rng)));
    el.orientation.set(e, rotate_by(Quat::Identity(), 1e-3 * Vec3(u(rng), u(rng), u(rng))));
  }
  return engine;
}

std::vector<double> sums_of(const Engine& engine) {
  const ElementStore& el = engine.elements();
  std::vector<double> v;
  for (const Vec3Array* a : {&el.force, &el.torque})
    for (const std::vector<double>* c : {&a->x, &a->y, &a->z}) v.insert(v.end(), c->begin(), c->end());
  for (std::size_t e = 0; e < el.size(); ++e) {
    const Mat3 s = engine.element_stress(static_cast<Index>(e));
    v.insert(v.end(), s.data(), s.data() + 9);
  }
  v.push_back(engine.elastic_energy());
  return v;
}

// T0 + gradient . (x - the box's centre) at every element's reference position.
std::vector<double> linear_field(const Engine& engine, const Vec3& gradient_K_per_m, double offset_K = 0) {
  const Vec3 centre = 0.5 * (engine.box_min() + engine.box_max());
  std::vector<double> T(engine.elements().size());
  for (std::size_t e = 0; e < T.size(); ++e)
    T[e] = engine.reference_temperature() + offset_K +
           gradient_K_per_m.dot(engine.elements().reference_position.get(e) - centre);
  return T;
}

double largest_stress(const Engine& engine) {
  double m = 0;
  for (std::size_t e = 0; e < engine.elements().size(); ++e)
    m = std::max(m, engine.element_stress(static_cast<Index>(e)).cwiseAbs().maxCoeff());
  return m;
}

// The mean sigma_xx of the lattice's slices x = kSpacing (k + 1/2), k in [first, last].
double slices_sigma_xx(const Engine& engine, int first, int last) {
  double s = 0;
  int n = 0;
  for (std::size_t e = 0; e < engine.elements().size(); ++e) {
    const int k = static_cast<int>(std::floor(engine.elements().reference_position.get(e).x() / kSpacing));
    if (k < first || k > last) continue;
    s += engine.element_stress(static_cast<Index>(e))(0, 0);
    ++n;
  }
  return s / n;
}

}  // namespace

TEST_CASE("a uniform temperature field gives the uniform temperature's forces bit for bit", "[coupling][determinism]") {
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    Engine uniform = shaken_two_phase(threads), field = shaken_two_phase(threads);
    const double T = uniform.reference_temperature() - 321.25;
    uniform.set_temperature(T);
    uniform.refresh_forces();
    field.set_temperature_field(std::vector<double>(field.elements().size(), T));
    field.refresh_forces();
    CHECK(field.temperature() == Approx(T).epsilon(1e-15));  // the volume-weighted mean
    CHECK(same_bits(sums_of(field), sums_of(uniform)));
    // A field is state: a restored engine has it, and the same sums.
    Engine restored(field.state(), threads);
    restored.refresh_forces();
    CHECK(restored.temperature_field() == field.temperature_field());
    CHECK(same_bits(sums_of(restored), sums_of(field)));
    // set_temperature() ends the field.
    field.set_temperature(T + 1);
    CHECK(field.temperature_field().empty());
  }
}

TEST_CASE("a rough temperature field gives the same bits on one and two threads", "[coupling][determinism]") {
  std::vector<std::vector<double>> runs;
  for (int threads : {1, 2}) {
    Engine engine = shaken_two_phase(threads);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-200.0, 50.0);
    std::vector<double> T(engine.elements().size());
    for (double& t : T) t = engine.reference_temperature() + u(rng);
    engine.set_temperature_field(T);
    engine.iterate(20);
    runs.push_back(sums_of(engine));
  }
  CHECK(same_bits(runs[0], runs[1]));
}

TEST_CASE("a temperature field of the wrong size or not finite is refused", "[coupling]") {
  Engine engine = shaken_two_phase(1);
  CHECK_THROWS_WITH(engine.set_temperature_field({300.0}), Catch::Contains("temperature field of 1 values"));
  std::vector<double> T(engine.elements().size(), 300.0);
  T[3] = std::nan("");
  CHECK_THROWS_WITH(engine.set_temperature_field(T), Catch::Contains("not finite at element 3"));
}

TEST_CASE("a linear temperature field leaves a free bar without stress", "[coupling][static]") {
  // A linear field is compatible: the strain alpha (T - T0) I of a linear T is the symmetric
  // gradient of a displacement, so a free body takes it without stress (Timoshenko & Goodier,
  // Theory of Elasticity, section 150). Along the bar (a stretch that varies along it) and across
  // it (bending), each of 100 K from end to end. The scale: the stress the same field gives
  // with every element held at its bonded place.
  Engine engine(testing::box_lattice(16, 4, 4, kSpacing), {testing::glass()}, EngineSettings{});
  for (const Vec3& direction : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 2, 3).normalized()}) {
    INFO("gradient along " << direction.transpose());
    const Engine bonded = engine;
    const double extent = (engine.box_max() - engine.box_min()).cwiseAbs().dot(direction.cwiseAbs());
    const std::vector<double> T = linear_field(engine, direction * (100.0 / extent));
    Engine held = bonded;
    held.set_temperature_field(T);
    held.refresh_forces();
    const double blocked = largest_stress(held);
    Engine free = bonded;
    free.set_temperature_field(T);
    const StaticReport rep = StaticSolver(free).equilibrate(free);
    // Converged: forces below 1e-6 of the blocked stress's on a facet, far below what the stress
    // check below resolves.
    CHECK(rep.residual_end < 1e-6 * blocked * kSpacing * kSpacing);
    const double left = largest_stress(free);
    INFO("blocked " << blocked << " Pa, free " << left << " Pa");
    CHECK(blocked > 1e6);
    CHECK(left < 1e-3 * blocked);
  }
}

TEST_CASE("a bar held at its ends under a linear field carries E alpha (T_mean - T0)", "[coupling][static]") {
  // Held axially at both ends, free across: sigma_xx is uniform along the bar and the ends do
  // not move, so the mean strain sigma_xx / E + alpha (T_mean - T0) is zero whatever the
  // field's slope: sigma_xx = -E alpha (T_mean - T0). E is the bar's own, measured by the same
  // ends pushed together by alpha (T_mean - T0) L at T0 (the free lattice expands by exactly
  // alpha dT, so a heated held bar is a free expansion pushed back). Compared in the middle
  // six slices (the held ends' own stresses fade within a width, 4 slices).
  const int n = 16;
  const double mean_dT = 20, span_dT = 40;
  auto held_bar = [&](Engine& e, double shift_m) {
    std::vector<std::uint8_t> held(e.elements().size(), 0);
    for (Face f : {Face::x_minus, Face::x_plus})
      for (Index k : e.faces()[static_cast<int>(f)]) held[k] = kFixX;
    for (Index k : e.faces()[static_cast<int>(Face::x_plus)]) {
      Vec3 x = e.elements().position.get(k);
      x.x() += shift_m;
      e.mutable_elements().position.set(k, x);
    }
    const StaticReport rep = StaticSolver(e, LinearMethod::cholmod_supernodal, held).equilibrate(e);
    CHECK(rep.residual_end < 1e-6 * 1e7 * kSpacing * kSpacing);  // converged: below 1e-6 of 10 MPa on a facet
    return slices_sigma_xx(e, 5, 10);
  };
  const Engine bonded(testing::box_lattice(n, 4, 4, kSpacing), {testing::glass()}, EngineSettings{});
  Engine field = bonded, uniform = bonded, pushed = bonded;
  field.set_temperature_field(linear_field(bonded, Vec3(span_dT / (n * kSpacing), 0, 0), mean_dT));
  uniform.set_temperature(bonded.reference_temperature() + mean_dT);
  const double alpha = testing::glass().alpha_mu_per_K;
  const double s_field = held_bar(field, 0), s_uniform = held_bar(uniform, 0);
  const double s_pushed = held_bar(pushed, -alpha * mean_dT * (n - 1) * kSpacing);
  INFO("sigma_xx: field " << s_field << ", uniform " << s_uniform << ", pushed " << s_pushed << " Pa");
  CHECK(s_pushed < -1e6);
  // The uniform case is the pushed one to the geometric nonlinearity, O(alpha dT) = 2e-4.
  CHECK(s_uniform == Approx(s_pushed).epsilon(1e-3));
  CHECK(s_field == Approx(s_pushed).epsilon(1e-2));
}
