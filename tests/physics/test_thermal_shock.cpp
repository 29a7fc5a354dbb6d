// Thermal shock through the thermal stage: a glass slab quenched at high Biot number carries
// under its cooled faces the stress E alpha (T0 - T) / (1 - nu) of a laterally constrained layer.
#include "support/thermal_samples.hpp"
#include "thermodem/static/static_solver.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <numeric>
#include <cmath>

using namespace dem;
using namespace dem::testing;

namespace {

constexpr int kSlices = 10;

struct Slices {
  std::array<double, kSlices> sigma{}, T{};  // mean in-plane stress (sigma_yy + sigma_zz) / 2 [Pa], mean T [K]
};

// Volume-weighted means over ten slices across x (by centre at bonding).
Slices slices_of(const Engine& engine) {
  Slices s;
  std::array<double, kSlices> volume{};
  const std::vector<double>& T = engine.temperature_field();
  for (std::size_t e = 0; e < engine.elements().size(); ++e) {
    const double u = (engine.elements().reference_position.get(e).x() - engine.box_min().x()) / kCubeSide_m;
    const int k = std::clamp(static_cast<int>(kSlices * u), 0, kSlices - 1);
    const double v = engine.element_volume(static_cast<Index>(e));
    const Mat3 sigma = engine.element_stress(static_cast<Index>(e));
    s.sigma[k] += v * 0.5 * (sigma(1, 1) + sigma(2, 2));
    s.T[k] += v * (T.empty() ? engine.temperature() : T[e]);
    volume[k] += v;
  }
  for (int k = 0; k < kSlices; ++k) {
    s.sigma[k] /= volume[k];
    s.T[k] /= volume[k];
  }
  return s;
}

// The y and z faces as rollers (their normal displacement held), as a thermal stage's held_faces.
void hold_rollers(Engine& e) {
  for (Face f : {Face::y_minus, Face::y_plus, Face::z_minus, Face::z_plus})
    e.impose_face_velocity(f, static_cast<int>(f) / 2, 0.0);
}

}  // namespace

TEST_CASE("a slab quenched at high Biot carries E alpha (T0 - T) / (1 - nu) under its faces", "[thermal_stage][shock]") {
  // The 1 mm glass cube, 2,000 elements, bonded at T0 = 393.15 K, its y and z faces rollers and
  // its x faces free: a slab whose in-plane strain is held, the short-time limit of a quenched
  // plate (whose hot core holds the cooled skin). Its x faces are quenched into 293.15 K at
  // h = 1e6 W/(m^2 K) (Biot h (L/2) / k = 500) for 20 ms, a skin depth sqrt(a t) = 0.1 mm, one
  // slice of ten. A layer at T with its in-plane strain held carries sigma = E alpha (T0 - T) /
  // (1 - nu) in plane (Timoshenko & Goodier, Theory of Elasticity, section 152: the plate's
  // thermal stress E alpha (T_mean - T) / (1 - nu), T_mean = T0 at short times). E / (1 - nu)
  // is measured on the same sample and rollers under a uniform cooling (a free x direction:
  // sigma_yy = E alpha dT / (1 - nu) exactly), slice by slice.
  const double T0 = 393.15, dT = 100, alpha = conducting_glass().alpha_mu_per_K;
  EngineSettings settings;
  settings.reference_temperature_K = T0;
  const Engine bonded(packed_millimetre_cube(2000), {conducting_glass()}, settings);

  Engine uniform = bonded;
  hold_rollers(uniform);
  uniform.set_temperature(T0 - dT);
  StaticSolver(uniform).equilibrate(uniform);
  const Slices u = slices_of(uniform);

  Engine quenched = bonded;
  quenched.set_breaking(false);
  ThermalStage stage;
  stage.duration_s = 0.02;
  stage.time_step_s = 2e-4;
  stage.iterations_per_step = 0;  // the elastic state depends on the field only: solved once at the end
  for (int f : {0, 1}) {
    stage.faces[f].kind = static_cast<std::uint8_t>(FaceCondition::convection);
    stage.faces[f].value.points = {{0.0, T0 - dT}};
    stage.faces[f].h.points = {{0.0, 1e6}};
  }
  stage.held_faces = {2, 3, 4, 5};
  ThermalRun run(quenched, stage);
  while (!run.done()) run.step();
  StaticSolver(quenched).equilibrate(quenched);  // the rollers still held (finish() frees them)
  const Slices q = slices_of(quenched);

  for (int k : {0, 1, kSlices - 2, kSlices - 1}) {
    const double modulus = u.sigma[k] / (alpha * dT);  // E / (1 - nu) of the slice
    const double expected = modulus * alpha * (T0 - q.T[k]);
    INFO("slice " << k << ": T " << q.T[k] << " K, sigma " << q.sigma[k] << " Pa, E alpha (T0 - T) / (1 - nu) "
                  << expected << " Pa, E / (1 - nu) " << modulus << " Pa; over E alpha dT / (1 - nu): "
                  << q.sigma[k] / (modulus * alpha * dT));
    CHECK(q.sigma[k] == Approx(expected).epsilon(0.10));
  }
  // The middle slices are still near T0: nearly unstressed.
  CHECK(std::fabs(q.sigma[kSlices / 2]) < 0.1 * u.sigma[kSlices / 2]);
  CHECK(run.finish().broken_bonds == 0);
}

namespace {

// The plate -b < x < b, at T0 and cooled from t = 0 on both faces by h (T - T_inf), Biot
// h b / k: theta = (T - T_inf) / (T0 - T_inf) = sum C_n cos(l_n x / b) exp(-l_n^2 a t / b^2),
// l_n tan l_n = Bi, C_n = 4 sin l_n / (2 l_n + sin 2 l_n) (Carslaw & Jaeger, Conduction of Heat
// in Solids, section 3.11). A free plate carries sigma = E alpha (T_mean - T) / (1 - nu) in plane
// (Timoshenko & Goodier, section 152): over E alpha (T0 - T_inf) / (1 - nu), theta_mean - theta.
struct BiotPlate {
  explicit BiotPlate(double biot) {
    for (int n = 0; n < 60; ++n) {  // l_n in (n pi, n pi + pi / 2): bisection of l sin l - Bi cos l
      double lo = n * M_PI, hi = n * M_PI + M_PI / 2;
      for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double f = mid * std::sin(mid) - biot * std::cos(mid);
        const double f_lo = lo * std::sin(lo) - biot * std::cos(lo);
        (f * f_lo > 0 ? lo : hi) = mid;
      }
      const double l = 0.5 * (lo + hi);
      lambda.push_back(l);
      C.push_back(4 * std::sin(l) / (2 * l + std::sin(2 * l)));
    }
  }
  // theta averaged over |x| / b in [u1, u2] (u1 < u2) at Fourier number Fo = a t / b^2.
  double theta(double u1, double u2, double Fo) const {
    double s = 0;
    for (std::size_t n = 0; n < lambda.size(); ++n)
      s += C[n] * (std::sin(lambda[n] * u2) - std::sin(lambda[n] * u1)) / (lambda[n] * (u2 - u1)) *
           std::exp(-lambda[n] * lambda[n] * Fo);
    return s;
  }
  // The free plate's stress over E alpha dT / (1 - nu), averaged over |x| / b in [u1, 1].
  double stress(double u1, double Fo) const { return theta(0, 1, Fo) - theta(u1, 1, Fo); }
  // The same at the surface |x| = b.
  double surface_stress(double Fo) const {
    double s = theta(0, 1, Fo);
    for (std::size_t n = 0; n < lambda.size(); ++n) s -= C[n] * std::cos(lambda[n]) * std::exp(-lambda[n] * lambda[n] * Fo);
    return s;
  }
  std::vector<double> lambda, C;
};

// Manson's fit of the plate's peak surface stress over E alpha dT / (1 - nu) at Biot number beta
// (S. S. Manson, Thermal Stress and Low-Cycle Fatigue, McGraw-Hill 1966; Hasselman, J. Am.
// Ceram. Soc. 52 (1969) 600, eq. 6).
double manson(double beta) { return 1.0 / (1.5 + 3.25 / beta - 0.5 * std::exp(-16.0 / beta)); }

}  // namespace

TEST_CASE("a plate quenched at a finite Biot number peaks at the plate's surface stress", "[thermal_stage][shock][biot][slow]") {
  // The 1 mm glass cube of the test above, its y and z faces rollers, its x faces cooled by h at
  // Biot h b / k = 1, 3 and 10 (b = L / 2), breaking off, statically equilibrated after every
  // thermal step. A slab whose in-plane strain is held carries, in slice k, E alpha (T0 - T_k) /
  // (1 - nu); the free plate adds the uniform in-plane strain that takes the mean in-plane force
  // off (superposition of a linear elastic state), so its stress over E alpha dT / (1 - nu) is
  // s_k - <s>, s_k the held slab's slice stress over that of the uniform cooling (the same
  // sample and rollers, slice by slice), <s> their volume-weighted mean. The peak over time of
  // the outer slices' (|x| / b in [0.8, 1]) is checked against the series solution's peak of
  // the same slice mean: 10 % allowed, the sum of the slice temperatures' error against the
  // series (up to 1.1 % of dT at the earliest times at this resolution, docs/thermal.md, up to
  // 5 % of a stress of 0.2 to 0.5 dT), the slice stress against its temperature (1 %, the test
  // above) and backward Euler's first-order error over 40 steps to the peak (2.5 %).
  const double T0 = 393.15, dT = 100, b = kCubeSide_m / 2;
  const Material glass = conducting_glass();
  const double a = glass.conductivity_W_per_m_K / (glass.density_kg_per_m3 * glass.specific_heat_J_per_kg_K);
  EngineSettings settings;
  settings.reference_temperature_K = T0;
  const Engine bonded(packed_millimetre_cube(2000), {glass}, settings);

  Engine uniform = bonded;
  hold_rollers(uniform);
  uniform.set_temperature(T0 - dT);
  StaticSolver(uniform).equilibrate(uniform);
  const Slices u = slices_of(uniform);
  std::array<double, kSlices> weight{};  // slice volume shares
  for (std::size_t e = 0; e < bonded.elements().size(); ++e) {
    const double x = (bonded.elements().reference_position.get(e).x() - bonded.box_min().x()) / kCubeSide_m;
    weight[std::clamp(static_cast<int>(kSlices * x), 0, kSlices - 1)] += bonded.element_volume(static_cast<Index>(e));
  }
  const double volume = std::accumulate(weight.begin(), weight.end(), 0.0);

  for (double biot : {1.0, 3.0, 10.0}) {
    const BiotPlate plate(biot);
    double Fo_peak = 0, series_peak = 0, surface_peak = 0;  // the series' outer-slice and surface peaks
    for (double Fo = 1e-4; Fo < 1.0; Fo += 1e-4) {
      if (plate.stress(0.8, Fo) > series_peak) series_peak = plate.stress(0.8, Fo), Fo_peak = Fo;
      surface_peak = std::max(surface_peak, plate.surface_stress(Fo));
    }
    ThermalStage stage;
    stage.duration_s = 2 * Fo_peak * b * b / a;
    stage.time_step_s = stage.duration_s / 80;
    stage.iterations_per_step = 0;
    for (int f : {0, 1}) {
      stage.faces[f].kind = static_cast<std::uint8_t>(FaceCondition::convection);
      stage.faces[f].value.points = {{0.0, T0 - dT}};
      stage.faces[f].h.points = {{0.0, biot * glass.conductivity_W_per_m_K / b}};
    }
    stage.held_faces = {2, 3, 4, 5};
    Engine quenched = bonded;
    quenched.set_breaking(false);
    ThermalRun run(quenched, stage);
    const StaticSolver solver(quenched);
    double peak = 0, t_peak = 0;
    while (!run.done()) {
      run.step();
      solver.equilibrate(quenched);
      const Slices q = slices_of(quenched);
      std::array<double, kSlices> s{};
      double mean = 0;
      for (int k = 0; k < kSlices; ++k) {
        s[k] = q.sigma[k] / u.sigma[k];
        mean += weight[k] / volume * s[k];
      }
      const double outer = 0.5 * (s[0] + s[kSlices - 1]) - mean;
      if (outer > peak) peak = outer, t_peak = run.time();
    }
    INFO("Biot " << biot << ": outer slice peak " << peak << " at Fo " << t_peak * a / (b * b) << "; series "
                 << series_peak << " at Fo " << Fo_peak << "; the series' surface peak " << surface_peak
                 << ", Manson's " << manson(biot));
    CHECK(peak == Approx(series_peak).epsilon(0.10));
    CHECK(run.finish().broken_bonds == 0);
  }
}
