// The Stepper in thermal mode (StepperSettings::thermal, docs/thermal.md "The stepper in thermal
// mode"): a quench stepped by a master as T_inf and h inputs gives the thermal stage's own
// result to the bit; a state saved mid-quench (both checkpoint encodings) continues bit for bit;
// the uniform mode's new outputs are its one temperature.
#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "support/thermal_samples.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace dem;
using namespace dem::testing;

namespace {

constexpr double kT0 = 393.15, kTinf = 293.15, kH = 1e5;  // a water quench of a hot part
constexpr double kDt = 1.0 / 1024;                         // the thermal step [s] (exact in binary)
constexpr int kSteps = 20, kPerMaster = 5;                 // 4 master steps of 5 thermal steps

Engine alumina_at(double T0_K) {
  EngineSettings s;
  s.threads = 1;
  s.reference_temperature_K = T0_K;
  return Engine(packed_millimetre_cube(1500), {conducting_alumina()}, s);
}

StepperSettings quench_mode() {
  StepperSettings s;
  s.thermal.on = true;
  s.thermal.time_step_s = kDt;
  s.thermal.iterations_per_step = 5;
  s.thermal.faces = 1u << static_cast<int>(Face::x_minus);  // one face quenched, the others adiabatic
  return s;
}

void master_step(Stepper& s) {
  s.set_surroundings(kTinf, kH);
  s.advance(kPerMaster * kDt);
}

}  // namespace

TEST_CASE("a Stepper in thermal mode quenched through its T_inf and h inputs is the thermal stage's quench",
          "[stepper][thermal]") {
  ThermalStage stage;
  stage.duration_s = kSteps * kDt;
  stage.time_step_s = kDt;
  stage.iterations_per_step = 5;
  ThermalFaceSpec& f = stage.faces[static_cast<int>(Face::x_minus)];
  f.kind = static_cast<std::uint8_t>(FaceCondition::convection);
  f.value.points = {{0.0, kTinf}};
  f.h.points = {{0.0, kH}};
  Engine staged = alumina_at(kT0);
  ThermalRun run(staged, stage);
  while (!run.done()) run.step();

  Stepper s(alumina_at(kT0), quench_mode());
  const StepperOutputs before = s.outputs();
  CHECK(before.T_min_K == kT0);
  CHECK(before.T_max_K == kT0);
  CHECK(before.T_face_K == kT0);
  for (int k = 0; k < kSteps / kPerMaster; ++k) master_step(s);
  CHECK(s.last_advance().thermal_steps == kPerMaster);
  CHECK(same_bits(s.engine().temperature_field(), staged.temperature_field()));
  CHECK(same_bits(s.engine().elements().position.x, staged.elements().position.x));
  CHECK(s.engine().iteration() == staged.iteration());

  // What a quench is: heat left through the quenched face only, so the face is colder than the
  // mean, nothing below T_inf or above T0 (backward Euler keeps the maximum principle).
  const StepperOutputs o = s.outputs();
  CHECK(o.T_K == staged.temperature());
  CHECK(o.T_K < kT0);
  CHECK(o.T_min_K >= kTinf);
  CHECK(o.T_max_K <= kT0);
  CHECK(o.T_min_K < o.T_face_K);
  CHECK(o.T_face_K < o.T_K);
  CHECK(s.state().master_time_s == kSteps * kDt);
}

TEST_CASE("a thermal-mode Stepper saved mid-quench continues bit for bit, both encodings", "[stepper][thermal][checkpoint]") {
  Stepper whole(alumina_at(kT0), quench_mode()), first(alumina_at(kT0), quench_mode());
  for (int k = 0; k < kSteps / kPerMaster; ++k) master_step(whole);
  master_step(first);
  master_step(first);
  const Checkpoint c = make_checkpoint(first.engine(), first.state());
  const std::vector<std::byte> bytes = serialize_checkpoint(c);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "thermodem-stepper-thermal.h5";
  write_checkpoint(c, file);
  for (const Checkpoint& back : {deserialize_checkpoint(bytes.data(), bytes.size()), read_checkpoint(file)}) {
    for (int threads : {1, 2}) {
      INFO(threads << " thread(s) after the restart");
      Stepper resumed(Engine(back.engine, threads), back.stepper);
      CHECK(resumed.state().input_h_W_per_m2_K == kH);
      master_step(resumed);
      master_step(resumed);
      CHECK(same_bits(resumed.engine().temperature_field(), whole.engine().temperature_field()));
      CHECK(same_bits(resumed.engine().elements().position.x, whole.engine().elements().position.x));
      CHECK(same_bits(resumed.engine().elements().velocity.z, whole.engine().elements().velocity.z));
      CHECK(resumed.state().history.checksum == whole.state().history.checksum);
    }
  }
  std::filesystem::remove(file);
}

TEST_CASE("the thermal mode's settings are checked, naming the key", "[stepper][thermal]") {
  StepperSettings s = quench_mode();
  s.thermal.time_step_s = 0;
  CHECK_THROWS_WITH(Stepper(alumina_at(kT0), s), Catch::Contains("thermal.time_step_s must be finite and > 0"));
  s = quench_mode();
  s.boundary = Boundary::imposed_strain;
  CHECK_THROWS_WITH(Stepper(alumina_at(kT0), s), Catch::Contains("needs the free boundary"));
  Stepper ok(alumina_at(kT0), quench_mode());
  CHECK_THROWS_WITH(ok.set_surroundings(-1, 10), Catch::Contains("T_inf must be a finite value > 0 K"));
  CHECK_THROWS_WITH(ok.set_surroundings(300, -1), Catch::Contains("h must be a finite value >= 0"));
}

TEST_CASE("in uniform mode the field outputs are the one temperature", "[stepper][thermal]") {
  Stepper s(cracking_inclusion_engine(3e7), StepperSettings{});
  s.set_temperature(700);
  s.advance(1);
  const StepperOutputs o = s.outputs();
  CHECK(o.T_min_K == o.T_K);
  CHECK(o.T_max_K == o.T_K);
  CHECK(o.T_face_K == o.T_K);
  CHECK(o.T_K == 700);
}
