// The thermal time integration (ThermalNetwork::step) against closed forms: the slab with one
// face held at a new temperature (erf, then the finite-slab series), the heat content under
// adiabatic and flux faces, the lumped cube under weak convection; thread-count independence.
#include "support/thermal_samples.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

using namespace dem;
using namespace dem::testing;
using Catch::Matchers::WithinRel;

namespace {

// A field with every element different: T0 + 10 K sin(golden-ratio multiples).
std::vector<double> rough_field(std::size_t n, double T0) {
  std::vector<double> T(n);
  for (std::size_t e = 0; e < n; ++e) T[e] = T0 + 10.0 * std::sin(0.618033988749895 * static_cast<double>(e * e % 977));
  return T;
}

// The slab [0, L] from T0, x = 0 held at T1 from t = 0, x = L adiabatic:
// (T - T1) / (T0 - T1) = sum_n 4 / ((2n+1) pi) sin(l_n x) exp(-l_n^2 a t), l_n = (2n+1) pi / (2L)
// (Carslaw & Jaeger, Conduction of Heat in Solids, 1959, section 3.3), to terms below 1e-12.
double slab_series(double x, double t, double L, double diffusivity) {
  double theta = 0;
  for (int n = 0; n < 100000; ++n) {
    const double l = (2 * n + 1) * kPi / (2 * L), decay = std::exp(-l * l * diffusivity * t);
    theta += 4 / ((2 * n + 1) * kPi) * std::sin(l * x) * decay;
    if (decay < 1e-12) break;
  }
  return theta;
}

// Over ten slices of the cube across x (by centre at bonding), the largest difference between
// the capacity-weighted means of T and of exact(x - x_min) over the slice's elements [K].
template <class Exact>
double worst_slice_error(const Engine& engine, const ThermalNetwork& net, const std::vector<double>& T, Exact exact) {
  double sum_T[10] = {}, sum_exact[10] = {}, sum_C[10] = {};
  const double* x = engine.elements().reference_position.component(0);
  for (std::size_t e = 0; e < net.size(); ++e) {
    const double u = x[e] - engine.box_min().x();
    const int s = std::clamp(static_cast<int>(10 * u / kCubeSide_m), 0, 9);
    const double C = net.capacity()[e];
    sum_T[s] += C * T[e];
    sum_exact[s] += C * exact(u);
    sum_C[s] += C;
  }
  double worst = 0;
  for (int s = 0; s < 10; ++s) worst = std::max(worst, std::fabs(sum_T[s] - sum_exact[s]) / sum_C[s]);
  return worst;
}

void advance(const ThermalNetwork& net, std::vector<double>& T, double dt, int n) {
  for (int k = 0; k < n; ++k) net.step(T, dt);
}

double mean_temperature(const ThermalNetwork& net, const std::vector<double>& T) {
  return net.heat_content(T) / net.total_capacity();
}

// The slab's worst slice errors, as shares of T1 - T0, at sqrt(a t) / L = 0.1, 0.15 and 0.2
// against erf and at a t / L^2 = 0.5 against the series; x- held at T1 from T0, the rest adiabatic.
std::array<double, 4> slab_errors(std::size_t elements) {
  const Material m = conducting_glass();
  const Engine engine = thermal_engine(packed_millimetre_cube(elements), {m});
  const double T0 = 300, T1 = 400, a = m.conductivity_W_per_m_K / (m.density_kg_per_m3 * m.specific_heat_J_per_kg_K);
  ThermalSettings s;
  s.faces[0] = {FaceCondition::temperature, T1, 0, 0};
  const ThermalNetwork net(engine, s);
  std::vector<double> T(net.size(), T0);
  // sqrt(a t) = 0.1, 0.15, 0.2 L: the far face's image term erfc((2L - x) / (2 sqrt(a t))) is
  // below erfc(2.5) = 4e-4 of T1 - T0 everywhere (x <= L), so erf is the solution there; then
  // a t / L^2 = 0.5, where the far face has warmed by about 60 % of T1 - T0: the series.
  // Backward Euler, 200 steps per interval: its first-order error is about dt / (2 t) of the
  // change, under 0.25 % of T1 - T0 from the first interval on.
  const double L2a = kCubeSide_m * kCubeSide_m / a;
  std::array<double, 4> errors{};
  double t = 0;
  int k = 0;
  for (const double tau : {0.01, 0.0225, 0.04, 0.5}) {
    const double target = tau * L2a;
    advance(net, T, (target - t) / 200, 200);
    t = target;
    const double root = 2 * std::sqrt(a * t);
    const auto erf_solution = [&](double x) { return T1 + (T0 - T1) * std::erf(x / root); };
    const auto series = [&](double x) { return T1 + (T0 - T1) * slab_series(x, t, kCubeSide_m, a); };
    errors[k++] = (tau < 0.1 ? worst_slice_error(engine, net, T, erf_solution) : worst_slice_error(engine, net, T, series)) /
                  (T1 - T0);
  }
  return errors;
}

}  // namespace

TEST_CASE("conduction: the slab with x- held at a new temperature follows erf, then the finite-slab series",
          "[conduction]") {
  const std::size_t elements = GENERATE(1500u, 4000u);
  const std::array<double, 4> e = slab_errors(elements);
  INFO(elements << " elements: worst slice errors " << e[0] << ", " << e[1] << ", " << e[2] << " (erf), " << e[3]
                << " (series)");
  for (const double x : e) CHECK(x <= 0.02);
}

TEST_CASE("conduction: the 10,000-element slab follows erf and the series", "[conduction][slow]") {
  const std::array<double, 4> e = slab_errors(10000);
  INFO("10000 elements: worst slice errors " << e[0] << ", " << e[1] << ", " << e[2] << " (erf), " << e[3]
                                             << " (series)");
  for (const double x : e) CHECK(x <= 0.02);
}

TEST_CASE("conduction: with adiabatic faces the heat content stays constant", "[conduction]") {
  const std::size_t elements = GENERATE(1500u, 4000u);
  const Engine engine = thermal_engine(packed_millimetre_cube(elements), {conducting_glass()});
  std::vector<double> T = rough_field(engine.elements().size(), 500);
  SECTION("explicit, 10^4 steps at 0.9 of the stable step") {
    // Each bond's flux enters its two ends with opposite signs, the same bits: only the update's
    // rounding (2^-53 of C T per element and step) changes the content, < 1e4 x 1.1e-16.
    ThermalSettings s;
    s.scheme = ThermalScheme::explicit_euler;
    const ThermalNetwork net(engine, s);
    const double H0 = net.heat_content(T), dt = net.explicit_time_step();
    advance(net, T, dt, 10000);
    INFO(elements << " elements, explicit: relative change " << net.heat_content(T) / H0 - 1);
    CHECK_THAT(net.heat_content(T), WithinRel(H0, 1e-10));
    // and it has spread: the field is near its mean (the 10 K roughness has diffused away)
    const double mean = H0 / net.total_capacity();
    CHECK(std::fabs(*std::max_element(T.begin(), T.end()) - mean) < 1.0);
  }
  SECTION("implicit, 100 steps") {
    // sum C dT = -dt 1.r, r the CG residual, |r| <= 1e-13 |rhs|, rhs ~ G 10 K: ~1e-16 of C T.
    const ThermalNetwork net(engine, ThermalSettings{});
    const double H0 = net.heat_content(T), dt = 50 * net.stable_time_step();
    advance(net, T, dt, 100);
    INFO(elements << " elements, implicit: relative change " << net.heat_content(T) / H0 - 1);
    CHECK_THAT(net.heat_content(T), WithinRel(H0, 1e-10));
  }
}

TEST_CASE("conduction: a flux face adds q A t to the heat content", "[conduction]") {
  const Engine engine = thermal_engine(packed_millimetre_cube(1500), {conducting_glass()});
  ThermalSettings s;
  const double q = 2e4;  // W/m^2 into the sample
  s.faces[static_cast<int>(Face::z_plus)] = {FaceCondition::flux, 0, q, 0};
  for (const ThermalScheme scheme : {ThermalScheme::explicit_euler, ThermalScheme::implicit_euler}) {
    s.scheme = scheme;
    const ThermalNetwork net(engine, s);
    std::vector<double> T(net.size(), 300);
    const double H0 = net.heat_content(T), dt = net.explicit_time_step();
    advance(net, T, dt, 200);
    // The shares add up to L^2 (to 1e-12, tested); the rest is round-off and CG's residual.
    const double added = q * kCubeSide_m * kCubeSide_m * 200 * dt;
    INFO(kThermalSchemeNames[static_cast<int>(scheme)] << ": relative error " << (net.heat_content(T) - H0) / added - 1);
    CHECK_THAT(net.heat_content(T) - H0, WithinRel(added, 1e-9));
  }
}

namespace {

// Alumina, h = 50 W/(m^2 K): Biot h (V / A) / k = 2.8e-4, so the cube stays uniform to that
// share and T_inf + (T0 - T_inf) exp(-h A t / C) holds to it (h A / C with the exact V and A).
// Backward Euler at dt = tau / 400: (1 + dt/tau)^-n against exp(-n dt / tau), 0.25 % at 2 tau.
// Checks the mean temperature at t = tau and 2 tau within 1 % of T - T_inf.
void check_lumped_cooling(std::size_t elements) {
  const Material m = conducting_alumina();
  const Engine engine = thermal_engine(packed_millimetre_cube(elements), {m});
  const double h = 50, T0 = 600, T_inf = 300;
  ThermalSettings s;
  for (auto& f : s.faces) f = {FaceCondition::convection, T_inf, 0, h};
  const ThermalNetwork net(engine, s);
  const double C = m.density_kg_per_m3 * m.specific_heat_J_per_kg_K * kCubeSide_m * kCubeSide_m * kCubeSide_m;
  const double tau = C / (h * 6 * kCubeSide_m * kCubeSide_m);
  std::vector<double> T(net.size(), T0);
  for (int k = 1; k <= 2; ++k) {
    advance(net, T, tau / 400, 400);
    const double exact = T_inf + (T0 - T_inf) * std::exp(-static_cast<double>(k));
    INFO(elements << " elements at t = " << k << " tau: relative error of T - T_inf "
                  << (mean_temperature(net, T) - T_inf) / (exact - T_inf) - 1);
    CHECK_THAT(mean_temperature(net, T) - T_inf, WithinRel(exact - T_inf, 0.01));
  }
}

}  // namespace

TEST_CASE("conduction: a conductive cube under weak convection cools as the lumped exponential", "[conduction]") {
  check_lumped_cooling(1500);
}

// CG needs many iterations per step here (the step is long against an element's diffusion time).
TEST_CASE("conduction: the 4,000-element cube under weak convection cools as the lumped exponential",
          "[conduction][slow]") {
  check_lumped_cooling(4000);
}

TEST_CASE("conduction: explicit lumped cooling of glass matches the exponential over a tenth of tau", "[conduction]") {
  // Glass, h = 5 W/(m^2 K): Biot 8e-4. Forward Euler at 0.9 of the stable step, about 3,900
  // steps to 0.1 tau: its own error (dt / (2 tau) of the change) is 1e-5.
  const Material m = conducting_glass();
  const Engine engine = thermal_engine(packed_millimetre_cube(1500), {m});
  const double h = 5, T0 = 600, T_inf = 300;
  ThermalSettings s;
  s.scheme = ThermalScheme::explicit_euler;
  for (auto& f : s.faces) f = {FaceCondition::convection, T_inf, 0, h};
  const ThermalNetwork net(engine, s);
  const double C = m.density_kg_per_m3 * m.specific_heat_J_per_kg_K * kCubeSide_m * kCubeSide_m * kCubeSide_m;
  const double tau = C / (h * 6 * kCubeSide_m * kCubeSide_m), dt = net.explicit_time_step();
  const int n = static_cast<int>(std::ceil(0.1 * tau / dt));
  std::vector<double> T(net.size(), T0);
  advance(net, T, dt, n);
  const double exact = T_inf + (T0 - T_inf) * std::exp(-n * dt / tau);
  // The change over 0.1 tau is about 29 K; 1 % of it.
  INFO(n << " explicit steps: relative error of the drop " << (T0 - mean_temperature(net, T)) / (T0 - exact) - 1);
  CHECK_THAT(T0 - mean_temperature(net, T), WithinRel(T0 - exact, 0.01));
}

TEST_CASE("conduction: the temperatures are the same bits on 1 and 2 threads", "[conduction][determinism]") {
  const SampleGeometry& g = packed_millimetre_cube(1500);
  ThermalSettings s;
  s.faces[0] = {FaceCondition::temperature, 400, 0, 0};
  s.faces[3] = {FaceCondition::convection, 280, 0, 1e3};
  std::vector<double> result[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const Engine engine = thermal_engine(g, {conducting_glass()}, threads);
    s.scheme = ThermalScheme::explicit_euler;
    const ThermalNetwork net(engine, s, threads);
    std::vector<double> T = rough_field(net.size(), 300);
    advance(net, T, net.explicit_time_step(), 50);
    s.scheme = ThermalScheme::implicit_euler;
    advance(ThermalNetwork(engine, s, threads), T, 1e-3, 5);
    result[threads - 1] = T;
  }
  REQUIRE(result[0].size() == result[1].size());
  CHECK(std::memcmp(result[0].data(), result[1].data(), result[0].size() * sizeof(double)) == 0);
}

TEST_CASE("conduction: bad thermal input is refused with the key", "[conduction]") {
  const SampleGeometry& g = packed_millimetre_cube(1500);
  Material no_cp = conducting_glass();
  no_cp.specific_heat_J_per_kg_K = 0;
  CHECK_THROWS_WITH(ThermalNetwork(thermal_engine(g, {no_cp}), ThermalSettings{}),
                    Catch::Matchers::Contains("specific_heat_J_per_kg_K"));
  const Engine engine = thermal_engine(g, {conducting_glass()});
  ThermalSettings s;
  s.faces[2] = {FaceCondition::convection, 300, 0, -1};
  CHECK_THROWS_WITH(ThermalNetwork(engine, s), Catch::Matchers::Contains("h_W_per_m2_K"));
  s = ThermalSettings{};
  s.scheme = ThermalScheme::explicit_euler;
  const ThermalNetwork net(engine, s);
  std::vector<double> T(net.size(), 300);
  CHECK_THROWS_WITH(net.step(T, 2 * net.stable_time_step()), Catch::Matchers::Contains("stable step"));
  CHECK_THROWS_WITH(net.solve_steady(T), Catch::Matchers::Contains("steady field needs"));
}
