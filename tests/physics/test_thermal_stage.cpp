// The thermal stage (virtual_tests/thermal_stage.hpp): conduction staggered with the mechanics
// on a packed sample. The lumped cube against the exponential through the stage, the stage's
// sample figures, a schedule of T_inf, and a stage continued from its state bit for bit.
#include "support/bits.hpp"
#include "support/thermal_samples.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace dem;
using namespace dem::testing;
using dem::testing::same_bits;

namespace {

ThermalFaceSpec convection(double h, double T_inf) {
  ThermalFaceSpec f;
  f.kind = static_cast<std::uint8_t>(FaceCondition::convection);
  f.value.points = {{0.0, T_inf}};
  f.h.points = {{0.0, h}};
  return f;
}

Engine alumina_at(double T0_K, int threads = 1) {
  EngineSettings s;
  s.threads = threads;
  s.reference_temperature_K = T0_K;
  return Engine(packed_millimetre_cube(1500), {conducting_alumina()}, s);
}

}  // namespace

TEST_CASE("a thermal stage cools the lumped cube as T_inf + (T0 - T_inf) exp(-h A t / C)", "[thermal_stage]") {
  // Alumina (k 30), h = 50 W/(m^2 K): Biot h (L/2) / k = 8e-4. The exact A = 6 L^2 and C =
  // rho c_p L^3. Backward Euler at tau / 400 errs by about dt t / (2 tau^2) = 0.125 % of the
  // drop at t = tau (docs/thermal.md: 0.153 % measured with the network alone); the mechanics'
  // 2 iterations per step do not change the temperatures.
  const double T0 = 393.15, T_inf = 293.15, h = 50, L = kCubeSide_m;
  const Material m = conducting_alumina();
  const double C = m.density_kg_per_m3 * m.specific_heat_J_per_kg_K * L * L * L, tau = C / (h * 6 * L * L);
  Engine engine = alumina_at(T0);
  ThermalStage stage;
  stage.duration_s = tau;
  stage.time_step_s = tau / 400;
  stage.iterations_per_step = 2;
  for (ThermalFaceSpec& f : stage.faces) f = convection(h, T_inf);
  ThermalRun run(engine, stage);
  while (!run.done()) run.step();
  const double exact = T_inf + (T0 - T_inf) * std::exp(-1.0);
  const double error = (engine.temperature() - exact) / (T0 - T_inf);
  INFO("T_mean " << engine.temperature() << " K, exact " << exact << " K, error " << error);
  CHECK(std::fabs(error) < 3e-3);
  CHECK(run.time() == tau);
  const ThermalResult r = run.finish();
  CHECK(r.steps == 400);
  CHECK(r.iterations == 800);
  CHECK(r.volume_m3 == Approx(L * L * L).epsilon(1e-12));
  CHECK(r.outer_face_area_m2 == Approx(6 * L * L).epsilon(1e-12));
  CHECK(r.heat_capacity_J_per_K == Approx(C).epsilon(1e-12));
  CHECK(r.T_max_K == T0);
  // Lumped: the field's spread inside is of order Biot x (T - T_inf) (the parabolic profile's
  // Bi / 2 for a slab); 2 Bi bounds it.
  const double biot = h * (L / 2) / m.conductivity_W_per_m_K;
  CHECK(r.T_min_K <= engine.temperature());
  CHECK(engine.temperature() - r.T_min_K < 2 * biot * (engine.temperature() - T_inf));
}

TEST_CASE("a thermal stage follows a schedule of T_inf", "[thermal_stage]") {
  // T_inf ramps from T0 to T0 + 30 K over the first 10 s, then holds. The conductive alumina
  // cools as one lump (Biot 0.03) with tau = C / (h A) = 3970 * 880 * 1e-3 / (6 * 2000) = 0.29 s;
  // backward Euler at dt = tau / 5.8 shrinks the lag by 1 / (1 + dt / tau) per step, to 1e-13 of
  // it over the 200 steps after the ramp: the sample ends at T0 + 30 K.
  const double T0 = 293.15;
  Engine engine = alumina_at(T0);
  ThermalStage stage;
  stage.duration_s = 20;
  stage.time_step_s = 0.05;
  stage.iterations_per_step = 0;
  ThermalFaceSpec f = convection(2000, T0);
  f.value.points = {{0.0, T0}, {10.0, T0 + 30}};
  for (ThermalFaceSpec& face : stage.faces) face = f;
  ThermalRun run(engine, stage);
  while (!run.done()) run.step();
  CHECK(engine.temperature() == Approx(T0 + 30).epsilon(1e-9));
}

TEST_CASE("a thermal stage continued from its state gives the uninterrupted stage's bits", "[thermal_stage][determinism]") {
  // One face quenched (h 1e5) under a bonded 393.15 K: a steep gradient, the mechanics moving.
  ThermalStage stage;
  stage.duration_s = 0.02;
  stage.time_step_s = 1e-3;
  stage.iterations_per_step = 5;
  stage.faces[0] = convection(1e5, 293.15);
  Engine whole = alumina_at(393.15), first = alumina_at(393.15);
  ThermalRun a(whole, stage);
  while (!a.done()) a.step();
  ThermalRun b(first, stage);
  for (int k = 0; k < 7; ++k) b.step();
  const StageState s = b.state();
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s) after the restart");
    Engine second(first.state(), threads);
    ThermalRun c(second, stage, &s);
    while (!c.done()) c.step();
    CHECK(same_bits(second.temperature_field(), whole.temperature_field()));
    CHECK(same_bits(second.elements().position.x, whole.elements().position.x));
    CHECK(same_bits(second.elements().velocity.z, whole.elements().velocity.z));
    CHECK(second.iteration() == whole.iteration());
  }
  CHECK(whole.temperature() < 393.15);
}

TEST_CASE("a thermal stage refuses what it cannot run, naming the key", "[thermal_stage]") {
  Engine engine = alumina_at(293.15);
  ThermalStage stage;
  stage.duration_s = 1;
  stage.time_step_s = 0;  // implicit (the default) needs a step
  CHECK_THROWS_WITH(ThermalRun(engine, stage), Catch::Contains("time_step_s must be > 0 with the implicit scheme"));
  stage.time_step_s = 0.1;
  stage.faces[2].kind = static_cast<std::uint8_t>(FaceCondition::convection);
  stage.faces[2].value.points = {{0.0, 300.0}};
  CHECK_THROWS_WITH(ThermalRun(engine, stage), Catch::Contains("faces.y_minus.h_W_per_m2_K: no value given"));
  stage.faces[2].h.points = {{1.0, 10.0}, {0.5, 20.0}};
  CHECK_THROWS_WITH(ThermalRun(engine, stage), Catch::Contains("faces.y_minus.h_W_per_m2_K: the times must increase"));
  stage.faces[2].h.points = {{0.0, 10.0}};
  stage.mechanics = StageSolver::static_equilibrium;
  CHECK_THROWS_WITH(ThermalRun(engine, stage), Catch::Contains("no static solver given"));
}
