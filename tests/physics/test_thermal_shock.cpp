// Thermal shock through the thermal stage: a glass slab quenched at high Biot number carries
// under its cooled faces the stress E alpha (T0 - T) / (1 - nu) of a laterally constrained layer.
#include "support/thermal_samples.hpp"
#include "thermodem/static/static_solver.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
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
