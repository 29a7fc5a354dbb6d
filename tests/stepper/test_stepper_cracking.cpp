// The Stepper's cracking measure (StepperState::kinetic_ratio, guards.cracking_kinetic_ratio):
// K / U over its ramps after its first break, sampled as a dilatometry samples it, so a Stepper
// cut into master steps of whole increments has the dilatometry's mean to the bit; the step
// guard's warning above the threshold and not at it; a checkpoint mid-cracking continuing with
// the same sums.
#include "support/lattice.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/stepper/step_guard.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

using namespace dem;

namespace {

constexpr double kT0 = 723.15;
constexpr double kStepK = 40;   // the master's step: 40 whole increments of 1 K
constexpr int kSteps = 10;      // 400 K of cooling, as the dilatometry below

StepperSettings fixed_ramp(double dT_per_iteration_K = 1.0) {
  StepperSettings s;
  s.max_dT_per_iteration_K = dT_per_iteration_K;
  s.relaxation = Relaxation::none;  // the direct ramp's bits (a dilatometry's)
  return s;
}

void advance_to(Stepper& s, int k) {
  s.set_temperature(kT0 - kStepK * k);
  s.advance(1.0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_positions(const Engine& a, const Engine& b) {
  const ElementStore &x = a.elements(), &y = b.elements();
  for (std::size_t e = 0; e < x.size(); ++e) {
    const Vec3 p = x.position.get(e), q = y.position.get(e);
    if (std::memcmp(p.data(), q.data(), sizeof(double) * 3) != 0) return false;
  }
  return x.size() == y.size();
}

std::size_t count(const std::vector<GuardWarning>& w, const std::string& quantity) {
  std::size_t n = 0;
  for (const GuardWarning& x : w) n += x.quantity == quantity;
  return n;
}

}  // namespace

TEST_CASE("a Stepper's K / U after its first break is a dilatometry's, however the master cuts the ramp",
          "[stepper][guards]") {
  DilatometryStage d;
  d.delta_T_K = -kStepK * kSteps;
  d.dT_per_iteration_K = 1.0;
  d.relax_iterations = 0;
  Engine direct = testing::cracking_inclusion_engine(3e7);
  DilatometryRun run(direct, d);
  while (!run.done()) run.step();
  const DilatometryResult r = run.result();
  REQUIRE(r.broken_end > 0);
  REQUIRE(r.kinetic_ratio_samples > 5);

  Stepper s(testing::cracking_inclusion_engine(3e7), fixed_ramp());
  CHECK(s.outputs().cracking_kinetic_ratio == 0);  // no break yet
  for (int k = 1; k <= kSteps; ++k) advance_to(s, k);
  REQUIRE(same_positions(s.engine(), direct));  // the same ramp, and the sampling reads the state only
  const KineticRatioStats& m = s.state().kinetic_ratio;
  CHECK(s.state().cracked);
  CHECK(m.n == r.kinetic_ratio_samples);
  CHECK(same_bits(m.peak, r.kinetic_ratio_peak));
  CHECK(same_bits(m.mean(), r.kinetic_ratio_mean));  // the same samples summed in the same order
  CHECK(same_bits(s.outputs().cracking_kinetic_ratio, r.kinetic_ratio_mean));
}

TEST_CASE("the step guard warns once of a cracking Stepper's K / U above guards.cracking_kinetic_ratio, not at it",
          "[stepper][guards]") {
  // Two guards watch the same run (a guard reads the state only). The means the guard judges are
  // those after the advances whose ramps since the first break span its ring-down; the largest
  // of them, m, as the threshold is not exceeded, one just below it is, exactly once. At 0.1 K
  // per iteration the 400 K ramp (4,000 iterations) of the weaker lattice (sigma_f 15 MPa: it breaks
  // at half the cooling) outlasts the ring-down after its first break.
  Stepper s(testing::cracking_inclusion_engine(1.5e7), fixed_ramp(0.1));
  GuardSettings quiet, loud;
  quiet.kinetic_strain_ratio = loud.kinetic_strain_ratio = INFINITY;  // this guard alone
  const auto name = [](const StepperSettingSpec& spec) { return std::string(spec.key); };
  StepGuard probe(s.engine(), quiet, name);  // to find the means judged
  double m = 0;
  {
    Stepper t(testing::cracking_inclusion_engine(1.5e7), fixed_ramp(0.1));
    for (int k = 1; k <= kSteps; ++k) {
      advance_to(t, k);
      if (t.state().cracked && t.state().cracking_iterations >= probe.ring_down_iterations())
        m = std::max(m, t.state().kinetic_ratio.mean());
    }
    INFO("ramp iterations since the first break " << t.state().cracking_iterations);
  }
  INFO("ring-down " << probe.ring_down_iterations() << " iterations");
  REQUIRE(m > 0);  // the ramp outlasts the ring-down after its first break
  quiet.cracking_kinetic_ratio = m;
  loud.cracking_kinetic_ratio = std::nextafter(m, 0.0);
  StepGuard at(s.engine(), quiet, name), below(s.engine(), loud, name, "stages[0].schedule.rate_control");
  std::vector<GuardWarning> heard_at, heard_below;
  for (int k = 1; k <= kSteps; ++k) {
    advance_to(s, k);
    for (GuardWarning& w : at.after_advance(s)) heard_at.push_back(w);
    for (GuardWarning& w : below.after_advance(s)) heard_below.push_back(w);
  }
  CHECK(count(heard_at, "cracking_kinetic_ratio") == 0);
  REQUIRE(count(heard_below, "cracking_kinetic_ratio") == 1);
  const GuardWarning& w = heard_below[0];
  CHECK(w.value == m);
  CHECK(w.threshold == loud.cracking_kinetic_ratio);
  CHECK_THAT(w.message, Catch::Contains("guards.cracking_kinetic_ratio") &&
                            Catch::Contains("lower max_dT_per_iteration_K") &&
                            Catch::Contains("or set stages[0].schedule.rate_control") &&
                            Catch::Contains("since its first break"));
}

TEST_CASE("a Stepper saved mid-cracking and restored continues with the same K / U sums, both encodings",
          "[stepper][guards][checkpoint]") {
  Stepper whole(testing::cracking_inclusion_engine(3e7), fixed_ramp());
  Stepper first(testing::cracking_inclusion_engine(3e7), fixed_ramp());
  int split = 0;
  for (int k = 1; k <= kSteps; ++k) {
    advance_to(whole, k);
    if (split == 0) {
      advance_to(first, k);
      if (first.state().kinetic_ratio.n > 0) split = k;  // cracking, with samples taken
    }
  }
  REQUIRE(split > 0);
  REQUIRE(split < kSteps);
  const Checkpoint c = make_checkpoint(first.engine(), first.state());
  const std::vector<std::byte> bytes = serialize_checkpoint(c);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "thermodem-stepper-cracking.h5";
  write_checkpoint(c, file);
  for (const Checkpoint& back : {deserialize_checkpoint(bytes.data(), bytes.size()), read_checkpoint(file)}) {
    Stepper resumed(Engine(back.engine, 1), back.stepper);
    CHECK(resumed.state().cracked);
    CHECK(resumed.state().broken_start == first.state().broken_start);
    CHECK(same_bits(resumed.state().kinetic_ratio.sum, first.state().kinetic_ratio.sum));
    for (int k = split + 1; k <= kSteps; ++k) advance_to(resumed, k);
    const StepperState &a = whole.state(), &b = resumed.state();
    CHECK(b.kinetic_ratio.n == a.kinetic_ratio.n);
    CHECK(b.cracking_iterations == a.cracking_iterations);
    CHECK(same_bits(b.kinetic_ratio.sum, a.kinetic_ratio.sum));
    CHECK(same_bits(b.kinetic_ratio.peak, a.kinetic_ratio.peak));
    CHECK(same_bits(resumed.outputs().cracking_kinetic_ratio, whole.outputs().cracking_kinetic_ratio));
    CHECK(same_positions(resumed.engine(), whole.engine()));
  }
  std::filesystem::remove(file);
}
