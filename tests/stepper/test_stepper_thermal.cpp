// The Stepper in thermal mode (StepperSettings::thermal, docs/thermal.md "The stepper in thermal
// mode"): a quench stepped by a master as T_inf and h inputs gives the thermal stage's own
// result to the bit; a state saved mid-quench (both checkpoint encodings) continues bit for bit;
// the uniform mode's new outputs are its one temperature.
#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "support/thermal_samples.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <initializer_list>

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

// The thermal stage's quench of kSteps thermal steps, the faces given in convection at their
// T_inf and h, the others adiabatic.
struct Convection {
  Face face;
  double T_inf_K, h_W_per_m2_K;
};
Engine staged_quench(std::initializer_list<Convection> faces) {
  ThermalStage stage;
  stage.duration_s = kSteps * kDt;
  stage.time_step_s = kDt;
  stage.iterations_per_step = 5;
  for (const Convection& c : faces) {
    ThermalFaceSpec& f = stage.faces[static_cast<int>(c.face)];
    f.kind = static_cast<std::uint8_t>(FaceCondition::convection);
    f.value.points = {{0.0, c.T_inf_K}};
    f.h.points = {{0.0, c.h_W_per_m2_K}};
  }
  Engine staged = alumina_at(kT0);
  {
    ThermalRun run(staged, stage);
    while (!run.done()) run.step();
  }
  return staged;
}

// The stepper's checkpoint read back from both encodings: the buffer and the HDF5 file `name`
// (one per test: ctest runs tests in parallel processes).
std::vector<Checkpoint> saved_both_ways(const Stepper& s, const char* name) {
  const Checkpoint c = make_checkpoint(s.engine(), s.state());
  const std::vector<std::byte> bytes = serialize_checkpoint(c);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / name;
  write_checkpoint(c, file);
  std::vector<Checkpoint> back;
  back.push_back(deserialize_checkpoint(bytes.data(), bytes.size()));
  back.push_back(read_checkpoint(file));
  std::filesystem::remove(file);
  return back;
}

}  // namespace

TEST_CASE("a Stepper in thermal mode quenched through its T_inf and h inputs is the thermal stage's quench",
          "[stepper][thermal]") {
  const Engine staged = staged_quench({{Face::x_minus, kTinf, kH}});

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
  for (const Checkpoint& back : saved_both_ways(first, "thermodem-stepper-thermal.h5")) {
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

// The faces' own inputs (FaceInputs): x_minus quenched by its own T_inf and h while x_plus
// follows the all-faces inputs is the thermal stage with those two faces' conditions, to the
// bit; saved with them (both encodings), the stepper continues bit for bit; a value of its own on
// a face not in convection, a negative h and a non-finite T_inf are refused, naming the input.
TEST_CASE("a thermal-mode Stepper's per-face inputs are the thermal stage's per-face conditions", "[stepper][thermal]") {
  constexpr double kWarmT = 500, kWarmH = 1e4;  // x_plus: warm air-like surroundings
  const Engine staged = staged_quench({{Face::x_minus, kTinf, kH}, {Face::x_plus, kWarmT, kWarmH}});

  StepperSettings mode = quench_mode();
  mode.thermal.faces |= 1u << static_cast<int>(Face::x_plus);
  const auto step = [](Stepper& s) {
    s.set_surroundings(kWarmT, kWarmH);
    s.set_face_surroundings(Face::x_minus, kTinf, kH);
    s.set_face_surroundings(Face::x_plus, kFollowT_inf_K, kFollowH);
    s.advance(kPerMaster * kDt);
  };
  Stepper s(alumina_at(kT0), mode), first(alumina_at(kT0), mode);
  for (int k = 0; k < kSteps / kPerMaster; ++k) step(s);
  CHECK(same_bits(s.engine().temperature_field(), staged.temperature_field()));
  CHECK(same_bits(s.engine().elements().position.x, staged.elements().position.x));

  step(first);
  step(first);
  for (const Checkpoint& back : saved_both_ways(first, "thermodem-stepper-faces.h5")) {
    Stepper resumed(Engine(back.engine, 1), back.stepper);
    CHECK(resumed.state().input_faces.T_inf_K[0] == kTinf);
    CHECK(resumed.state().input_faces.h_W_per_m2_K[0] == kH);
    CHECK(resumed.state().input_faces.h_W_per_m2_K[1] == kFollowH);
    resumed.set_surroundings(kWarmT, kWarmH);  // x_minus keeps its own inputs from the state
    resumed.advance(kPerMaster * kDt);
    step(resumed);
    CHECK(same_bits(resumed.engine().temperature_field(), s.engine().temperature_field()));
    CHECK(resumed.state().history.checksum == s.state().history.checksum);
  }
  // A format 7 file has no face inputs (a reader of format 7 does not look for them): every face
  // follows the all-faces inputs.
  {
    const std::filesystem::path old = std::filesystem::temp_directory_path() / "thermodem-stepper-faces-7.h5";
    detail::CheckpointDefects seven;
    seven.format_version = 7;
    detail::write_checkpoint_for_test(make_checkpoint(first.engine(), first.state()), old, seven);
    const Checkpoint back = read_checkpoint(old);
    std::filesystem::remove(old);
    CHECK(back.format_version == 7);
    CHECK(!back.stepper.input_faces.any());
    CHECK(back.stepper.input_h_W_per_m2_K == kWarmH);
  }
  // A face given the all-faces values is the same quench, to the bit; the digest still tells the
  // two histories apart (it folds the faces' own inputs once one is set).
  Stepper alone(alumina_at(kT0), quench_mode()), own(alumina_at(kT0), quench_mode());
  master_step(alone);
  own.set_face_surroundings(Face::x_minus, kTinf, kH);
  master_step(own);
  CHECK(same_bits(own.engine().temperature_field(), alone.engine().temperature_field()));
  CHECK(own.state().history.checksum != alone.state().history.checksum);

  using Catch::Contains;
  CHECK_THROWS_WITH(s.set_face_surroundings(Face::y_plus, 300, kFollowH),
                    Contains("T_inf_y_plus: face y_plus is not in convection (the scenario's stepper.thermal.faces "
                             "lists x_minus, x_plus)"));
  CHECK_NOTHROW(s.set_face_surroundings(Face::y_plus, kFollowT_inf_K, kFollowH));
  CHECK_THROWS_WITH(s.set_face_surroundings(Face::x_plus, kFollowT_inf_K, -3),
                    Contains("h_x_plus must be >= 0 W/(m2.K), or -1 to follow h, got -3"));
  CHECK_THROWS_WITH(s.set_face_surroundings(Face::x_plus, std::nan(""), kFollowH), Contains("T_inf_x_plus must be finite"));
  Stepper uniform(cracking_inclusion_engine(3e7), StepperSettings{});
  CHECK_THROWS_WITH(uniform.set_face_surroundings(Face::x_minus, 300, kFollowH), Contains("uniform mode"));
}
