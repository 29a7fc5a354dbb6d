// The stage runners (virtual_tests.hpp) stopped at any step, their engine and StageState passed
// through a checkpoint (HDF5 file or state buffer) and continued by new runners on a rebuilt
// engine, end with the bits of an uninterrupted stage: results and engine state, in a
// dilatometry with breaks and CTE regressions, a destructive tensile test (before the peak,
// after the drop, in the hold), a relaxation and a schedule through the Stepper.
#include "support/lattice.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <unistd.h>

using namespace dem;
namespace fs = std::filesystem;

namespace {


bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

// The engine's state as bytes (through the checkpoint buffer, so every array is compared).
std::vector<std::byte> bytes_of(const Engine& e) {
  Checkpoint c;
  c.engine = e.state();
  c.engine.settings.threads = 0;
  return serialize_checkpoint(c);
}

// A schedule on the cracking lattice, cut after `steps` advances, sent through a state buffer
// and continued to its end on `threads` threads: the state at the cut, the continued stepper and
// its result.
struct ContinuedSchedule {
  Checkpoint cut;
  Stepper stepper;
  ScheduleResult result;
};
ContinuedSchedule continued_schedule(const StepperSettings& ss, const ScheduleStage& sch, int steps, int threads) {
  Stepper part(testing::cracking_inclusion_engine(3e7), ss);
  ScheduleRun r(part, sch);
  for (int k = 0; k < steps; ++k) r.step();
  Checkpoint c;
  c.engine = part.engine().state();
  c.stepper = part.state();
  c.stage = r.state();
  const std::vector<std::byte> b = serialize_checkpoint(c);
  Checkpoint back = deserialize_checkpoint(b.data(), b.size());
  ContinuedSchedule out{back, Stepper(Engine(back.engine, threads), back.stepper), {}};
  ScheduleRun rest(out.stepper, sch, &out.cut.stage);
  while (!rest.done()) rest.step();
  out.result = rest.result();
  return out;
}

// The engine and stage state of `e` and `s` after a checkpoint: through an HDF5 file when
// `file`, else through a state buffer.
std::pair<Engine, StageState> through_checkpoint(const Engine& e, const StageState& s, bool file, int threads) {
  Checkpoint c;
  c.engine = e.state();
  c.stage = s;
  Checkpoint back;
  if (file) {
    const fs::path p = fs::temp_directory_path() / ("thermodem-test-stage-" + std::to_string(::getpid()) + ".h5");
    write_checkpoint(c, p);
    back = read_checkpoint(p);
    fs::remove(p);
  } else {
    const std::vector<std::byte> b = serialize_checkpoint(c);
    back = deserialize_checkpoint(b.data(), b.size());
  }
  return {Engine(back.engine, threads), back.stage};
}

void check_same(const DilatometryResult& a, const DilatometryResult& b) {
  CHECK(same(a.alpha_M, b.alpha_M));
  CHECK(same(a.length_start, b.length_start));
  CHECK(same(a.length_end, b.length_end));
  CHECK(same(a.residual_force_ratio, b.residual_force_ratio));
  CHECK(same(a.first_break_T_K, b.first_break_T_K));
  CHECK(a.iterations == b.iterations);
  CHECK(a.broken_end == b.broken_end);
  REQUIRE(a.fits.size() == b.fits.size());
  for (std::size_t k = 0; k < a.fits.size(); ++k) {
    CHECK(same(a.fits[k].alpha_M, b.fits[k].alpha_M));
    CHECK(a.fits[k].points == b.fits[k].points);
  }
}

void check_same(const TensileResult& a, const TensileResult& b) {
  CHECK(same(a.E_M_Pa, b.E_M_Pa));
  CHECK(same(a.E_M_fit_Pa, b.E_M_fit_Pa));
  CHECK(same(a.nu_M, b.nu_M));
  CHECK(same(a.strain_xx, b.strain_xx));
  CHECK(same(a.stress_xx_Pa, b.stress_xx_Pa));
  CHECK(a.failed == b.failed);
  CHECK(same(a.sigma_f_M_Pa, b.sigma_f_M_Pa));
  CHECK(same(a.peak_force_N, b.peak_force_N));
  CHECK(same(a.strain_at_peak, b.strain_at_peak));
  CHECK(a.iterations == b.iterations);
  CHECK(a.broken_bonds == b.broken_bonds);
}

DilatometryStage cooling() {
  DilatometryStage d;
  d.delta_T_K = -400;
  d.dT_per_iteration_K = 1.0;
  d.relax_iterations = 60;
  d.fits = {{"alpha_hot", 723.15, 600}, {"alpha_cold", 600, 323.15}};
  return d;
}

TensileStage pulling() {
  TensileStage t;
  t.displacement_per_iteration_m = 2e-10;
  t.max_strain = 4e-3;
  t.hold_iterations = 40;
  t.stop_at_failure = false;
  return t;
}

}  // namespace

TEST_CASE("a dilatometry continued from its state mid-ramp and mid-relaxation ends with the same bits", "[stage]") {
  const DilatometryStage d = cooling();
  Engine ref = testing::cracking_inclusion_engine(3e7);
  const DilatometryResult a = run_dilatometry(ref, d);
  REQUIRE(a.broken_end > 0);               // the mismatch cracks the glass ...
  REQUIRE(a.first_break_T_K < 723.15 - 10);  // ... after the first split: its state crosses one
  REQUIRE(a.fits[0].points > 10);
  REQUIRE(a.fits[1].points > 10);
  // Before the first break, in the ramp after it, in the relaxation.
  for (const std::uint64_t split : {std::uint64_t{10}, std::uint64_t{150}, std::uint64_t{400 + 30}}) {
    for (const bool file : {false, true}) {
      INFO("split after step " << split << (file ? ", HDF5 file" : ", state buffer"));
      Engine e = testing::cracking_inclusion_engine(3e7);
      DilatometryRun first(e, d);
      while (first.state().step < split) first.step();
      auto [resumed, state] = through_checkpoint(e, first.state(), file, file ? 2 : 1);
      DilatometryRun second(resumed, d, &state);
      while (!second.done()) second.step();
      check_same(a, second.result());
      CHECK(bytes_of(resumed) == bytes_of(ref));
    }
  }
}

TEST_CASE("a rate-controlled dilatometry continued mid-ramp, mid-burst and mid-relaxation ends with the same bits",
          "[stage]") {
  DilatometryStage d = cooling();
  d.control = {1e-3, 1.0 / 8};  // slows through the cracking (tests/stepper/test_rate_control.cpp)
  Engine ref = testing::cracking_inclusion_engine(3e7);
  DilatometryRun whole(ref, d);
  std::uint64_t first_slow = 0;  // the first step the controller slowed
  while (!whole.done()) {
    whole.step();
    if (first_slow == 0 && whole.state().slow_steps > 0) first_slow = whole.state().step;
  }
  const DilatometryResult a = whole.result();
  REQUIRE(a.broken_end > 0);
  REQUIRE(a.slow_iterations > 0);
  REQUIRE(a.ramp_iterations > 400);  // the fixed ramp's 400 increments, slowed
  // Before any slowing, just after the controller first slowed (U cached between evaluations,
  // not on a multiple of kRampEnergyEvery), and in the relaxation.
  for (const std::uint64_t split : {std::uint64_t{7}, first_slow + 3, a.ramp_iterations + 25}) {
    for (const bool file : {false, true}) {
      INFO("split after step " << split << (file ? ", HDF5 file" : ", state buffer"));
      Engine e = testing::cracking_inclusion_engine(3e7);
      DilatometryRun first(e, d);
      while (first.state().step < split) first.step();
      auto [resumed, state] = through_checkpoint(e, first.state(), file, file ? 2 : 1);
      DilatometryRun second(resumed, d, &state);
      while (!second.done()) second.step();
      const DilatometryResult b = second.result();
      check_same(a, b);
      CHECK(b.ramp_iterations == a.ramp_iterations);
      CHECK(b.slow_iterations == a.slow_iterations);
      CHECK(same(b.kinetic_ratio_peak, a.kinetic_ratio_peak));
      CHECK(same(b.kinetic_ratio_mean, a.kinetic_ratio_mean));
      CHECK(bytes_of(resumed) == bytes_of(ref));
    }
  }
}

TEST_CASE("a destructive tensile test continued before the peak, after the drop and in the hold ends with the same bits",
          "[stage]") {
  const TensileStage t = pulling();
  Engine ref = testing::cracking_inclusion_engine(3e7);
  ref.iterate(5);
  const std::size_t broken_before = ref.broken_bonds();
  TensileRun whole(ref, t);
  std::uint64_t drop_step = 0, steps = 0;
  while (!whole.done()) {
    whole.step();
    ++steps;
    if (whole.state().failed && drop_step == 0) drop_step = whole.state().step;
  }
  const std::uint64_t loading = whole.state().step;
  const TensileResult a = whole.finish();
  REQUIRE(a.failed);  // a stress drop of more than 20 % after bonds broke
  REQUIRE(a.broken_bonds > 0);
  REQUIRE(ref.broken_bonds() > broken_before);
  REQUIRE(drop_step > 20);
  for (const std::uint64_t split : {drop_step / 2, drop_step + 5, loading + t.hold_iterations / 2}) {
    INFO("split after " << split << " of " << steps << " steps (the drop at " << drop_step << ")");
    Engine e = testing::cracking_inclusion_engine(3e7);
    e.iterate(5);
    TensileRun first(e, t);
    for (std::uint64_t k = 0; k < split; ++k) first.step();
    auto [resumed, state] = through_checkpoint(e, first.state(), split % 2 == 1, 1);
    TensileRun second(resumed, t, &state);
    while (!second.done()) second.step();
    check_same(a, second.finish());
    CHECK(bytes_of(resumed) == bytes_of(ref));
  }
}

TEST_CASE("a relaxation and a schedule continued from their state end with the same bits", "[stage]") {
  const RelaxStage relax{80};
  Engine ref = testing::cracking_inclusion_engine(3e7);
  ref.set_temperature(700);
  run_relax(ref, relax);
  Engine e = testing::cracking_inclusion_engine(3e7);
  e.set_temperature(700);
  RelaxRun first(e, relax);
  for (int k = 0; k < 33; ++k) first.step();
  auto [resumed, state] = through_checkpoint(e, first.state(), true, 2);
  RelaxRun second(resumed, relax, &state);
  while (!second.done()) second.step();
  CHECK(second.state().step == 80);
  CHECK(bytes_of(resumed) == bytes_of(ref));

  ScheduleStage sch;
  sch.points = {{0, 723.15}, {50, 703.15}, {90, 713.15}};
  sch.master_step_s = 10;
  StepperSettings ss;
  ss.max_dT_per_iteration_K = 0.5;
  ss.relax_max_iterations = 40;
  Stepper whole(testing::cracking_inclusion_engine(3e7), ss);
  ScheduleRun all(whole, sch);
  while (!all.done()) all.step();
  const ScheduleResult a = all.result();
  CHECK(a.advances == 9);
  CHECK(a.T_min_K == 703.15);  // the range it went through, not its first and last
  CHECK(a.T_max_K == 723.15);
  const ContinuedSchedule cont = continued_schedule(ss, sch, 4, 1);
  const Stepper& continued = cont.stepper;
  const ScheduleResult& z = cont.result;
  CHECK(z.advances == a.advances);
  CHECK(z.iterations == a.iterations);
  CHECK((same(z.T_min_K, a.T_min_K) && same(z.T_max_K, a.T_max_K) && same(z.master_time_s, a.master_time_s)));
  CHECK(continued.state().history.checksum == whole.state().history.checksum);
  CHECK(bytes_of(continued.engine()) == bytes_of(whole.engine()));

  // The same schedule with a controlled ramp, continued mid-way through the stepper's state.
  ss.ramp_control = {1e-3, 1.0 / 8};
  ss.max_dT_per_iteration_K = 1.0;
  Stepper whole_c(testing::cracking_inclusion_engine(3e7), ss);
  ScheduleRun all_c(whole_c, sch);
  while (!all_c.done()) all_c.step();
  const ContinuedSchedule cont_c = continued_schedule(ss, sch, 3, 2);
  CHECK(cont_c.cut.stepper.ramp_energy_J >= 0);  // evaluated before the cut: resumed from the state
  const Stepper& continued_c = cont_c.stepper;
  CHECK(continued_c.state().history.checksum == whole_c.state().history.checksum);
  CHECK(bytes_of(continued_c.engine()) == bytes_of(whole_c.engine()));
}

TEST_CASE("a runner refuses another stage kind's state", "[stage]") {
  Engine e = testing::cracking_inclusion_engine(3e7);
  StageState s;
  s.kind = StageKind::tensile;
  s.fits.resize(1);
  const DilatometryStage d = cooling();
  CHECK_THROWS_WITH(DilatometryRun(e, d, &s), Catch::Contains("tensile") && Catch::Contains("dilatometry"));
  s.kind = StageKind::dilatometry;
  CHECK_THROWS_WITH(DilatometryRun(e, d, &s), Catch::Contains("1 fits") && Catch::Contains("2"));
}
