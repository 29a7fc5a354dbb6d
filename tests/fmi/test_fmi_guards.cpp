// The physics guards inside the FMU (libdem/probes/guards.hpp, as `thermodem run` applies them):
// a doStep that leaves a non-finite or escaped state answers Error with the iteration, element
// and quantity in the log; the master can restore a state it took before (the standard's way
// out of Error) and continue bit for bit; energy created in a step answers Warning.
// The faulty states are made the way a damaged or foreign state would arrive: a serialized FMU
// state whose sample is edited (fmu/snapshot.hpp), then deserialized and set.
#include "fmi/fmi_support.hpp"
#include "fmu/snapshot.hpp"
#include "thermodem/core/number_text.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <limits>

using namespace fmi_test;
using Catch::Matchers::Contains;
using fmi_master::kError;
using fmi_master::kOK;
using fmi_master::kWarning;

namespace {

constexpr double kStep = 43.0;  // 43 K of cooling per step

// The FMU state of `in` now, serialized, with its sample edited by `edit`, put back as a new
// state of `in`.
template <class Edit>
void* edited_state(Instance& in, void* good, Edit edit) {
  std::vector<std::uint8_t> bytes;
  REQUIRE(in.serialize_state(good, bytes) == kOK);
  thermodem::fmu::Snapshot s =
      thermodem::fmu::deserialize_snapshot(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
  REQUIRE(s.checkpoint);
  edit(s.checkpoint->engine.elements);
  const std::vector<std::byte> edited = thermodem::fmu::serialize_snapshot(s);
  const auto* p = reinterpret_cast<const std::uint8_t*>(edited.data());
  void* bad = nullptr;
  REQUIRE(in.deserialize_state(std::vector<std::uint8_t>(p, p + edited.size()), &bad) == kOK);
  return bad;
}

// The last log record of `status` or worse, or "".
std::string last_logged(const Instance& in, int status) {
  for (auto r = in.log().rbegin(); r != in.log().rend(); ++r)
    if (r->status >= status) return r->message;
  return "";
}

void guarded_steps(const fs::path& file) {
  auto fmu = Fmu::open(file);
  const std::uint32_t T = vr_of(*fmu, "T");

  // The uninterrupted reference: three steps of the cooling.
  std::vector<Outputs> reference;
  {
    auto ref = start(*fmu, "reference");
    double t = 0;
    reference = cool(*ref, t, kStep, 3 * kStep);
  }

  auto in = start(*fmu, "guarded");
  double t = 0;
  cool(*in, t, kStep, 2 * kStep);
  void* good = nullptr;
  REQUIRE(in->get_state(&good) == kOK);
  REQUIRE(in->set_real(T, cooling_T(t + kStep)) == kOK);

  SECTION("a NaN velocity: Error naming the iteration, element and quantity, then restored and continued") {
    void* bad = edited_state(*in, good, [](dem::ElementStore& el) {
      el.velocity.x[7] = std::numeric_limits<double>::quiet_NaN();
    });
    REQUIRE(in->set_state(bad) == kOK);
    REQUIRE(in->do_step(t, kStep) == kError);
    const std::string why = last_logged(*in, kError);
    CHECK_THAT(why, Contains("physics guards") && Contains("iteration ") && Contains(": element ") &&
                        Contains(" = nan") && Contains("restore an FMU state"));
    // The instance is in its error state: no further step, but a state taken before restores it.
    CHECK(in->do_step(t, kStep) == kError);
    CHECK(in->get_state(&bad) == kError);  // no state of the faulty sample is handed out
    REQUIRE(in->set_state(good) == kOK);
    REQUIRE(in->set_real(T, cooling_T(t + kStep)) == kOK);
    REQUIRE(in->do_step(t, kStep) == kOK);
    CHECK(read_outputs(*in, t + kStep) == reference.back());  // as if the fault had never been
    REQUIRE(in->free_state(&bad) == kOK);
  }
  SECTION("an element thrown out of the sample (1e6 m/s): Error naming the element and the threshold") {
    // 1e6 m/s is 1 mm per iteration (dt ~ 1e-9 s), more than the 0.68 mm box: the guards run at
    // the step's end, by when element 7 has dragged its neighbours out too; the first in index
    // order is named.
    void* bad = edited_state(*in, good, [](dem::ElementStore& el) { el.velocity.x[7] = 1e6; });  // [m/s]
    REQUIRE(in->set_state(bad) == kOK);
    REQUIRE(in->do_step(t, kStep) == kError);
    CHECK_THAT(last_logged(*in, kError), Contains(": element ") && Contains(" left the sample: position x = ") &&
                                             Contains("guards.escape_fraction 0.1"));
    REQUIRE(in->set_state(good) == kOK);
    REQUIRE(in->free_state(&bad) == kOK);
    REQUIRE(in->terminate() == kOK);
  }
  SECTION("energy put into a sample at rest (every element at 0.2 m/s): Warning, the step completes") {
    // At T0 with no strain the loads store nothing: the bound is the 1e-12 strain floor's
    // energy, ~1e-22 J here. A uniform velocity is a rigid translation: its bonds stay as they
    // were, so no force acts and Cundall's local damping (which takes a fraction of |F|) takes
    // nothing out; its kinetic energy, ~1e-8 J (the sample's ~6e-7 kg at 0.2 m/s), stays.
    auto rest = start(*fmu, "at rest");
    void* at_rest = nullptr;
    REQUIRE(rest->get_state(&at_rest) == kOK);
    void* moving = edited_state(*rest, at_rest, [](dem::ElementStore& el) {
      for (std::size_t i = 0; i < el.size(); ++i) el.velocity.x[i] = 0.2;
    });
    REQUIRE(rest->set_state(moving) == kOK);
    const auto status = rest->do_step(0.0, kStep);  // T held at 723.15 K
    INFO(last_logged(*rest, kWarning));
    CHECK(status == kWarning);
    CHECK_THAT(last_logged(*rest, kWarning), Contains("kinetic energy") && Contains("energy is being created"));
    REQUIRE(rest->set_state(at_rest) == kOK);
    CHECK(rest->do_step(0.0, kStep) == kOK);  // the sample at rest again: no warning
    REQUIRE(rest->free_state(&moving) == kOK);
    REQUIRE(rest->free_state(&at_rest) == kOK);
  }
  REQUIRE(in->free_state(&good) == kOK);
}

// The 450 -> 20 C cooling (cooling_T) stepped as a master steps it, kStep per step, accepting
// Warning; `after(status)` sees each step's status.
template <class After>
void cool_in_steps(Instance& inst, std::uint32_t T, After after) {
  for (double t = 0; t < 430.0 - 1e-9;) {
    const double next = next_time(t, kStep);
    REQUIRE(inst.set_real(T, cooling_T(next)) == kOK);
    const auto status = inst.do_step(t, next - t);
    INFO(last_logged(inst, kWarning));
    REQUIRE((status == kOK || status == kWarning));
    after(status);
    t = next;
  }
}

// The 450 -> 20 C cooling of the small scenario, its local damping replaced, stepped as a
// master steps it (kStep), accepting Warning: the statuses and the warnings logged.
struct Cooled {
  int warning_steps = 0;
  std::vector<std::string> quasi_static;  // the step guard's warnings (logStatusWarning)
  std::int32_t broken = 0;
};
Cooled cool_with_damping(const fs::path& file, const std::string& damping, const std::string& relaxation,
                         const fs::path& dir) {
  std::ifstream in(kSmallScenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "local_damping: 0.3";
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "local_damping: " + damping);
  fs::create_directories(dir);
  const fs::path scenario = dir / ("damping_" + damping + ".yaml");
  std::ofstream(scenario) << text;  // the cracking guard off (small.yaml): the vibration guard alone

  auto fmu = Fmu::open(file);
  Settings s;
  s.scenario = scenario.string();
  s.relaxation = relaxation;
  auto inst = start(*fmu, "damping " + damping, s);
  Cooled c;
  cool_in_steps(*inst, vr_of(*fmu, "T"), [&](auto status) { c.warning_steps += status == kWarning; });
  for (const auto& r : inst->log())
    if (r.status == kWarning && r.category == "logStatusWarning" &&
        r.message.find("guards.kinetic_strain_ratio") != std::string::npos)
      c.quasi_static.push_back(r.message);
  REQUIRE(inst->get_integer(vr_of(*fmu, "broken_bonds"), c.broken) == kOK);
  return c;
}

// A stepped cooling that cracks the sample: undamped, the energy each break releases stays in
// the sample as vibration (the trap of a scenario written from the key table alone), and the
// step guard says so once, naming the key; damped as the bundled scenarios are, it is silent.
void stepped_damage_guard(const fs::path& file) {
  const fs::path dir = fs::temp_directory_path() / ("thermodem-fmi-guard-" + file.stem().string());
  for (const char* relaxation : {"hold", "every_step"}) {
    INFO("relaxation " << relaxation);
    const Cooled undamped = cool_with_damping(file, "0", relaxation, dir);
    REQUIRE(undamped.broken > 0);
    REQUIRE(undamped.quasi_static.size() == 1);  // once, not at every step
    CHECK(undamped.warning_steps == 1);
    CHECK_THAT(undamped.quasi_static[0], Contains("raise integrator.local_damping (0 here") &&
                                             Contains("the parameter max_dT_per_iteration") &&
                                             Contains("iterations into its ramp"));
    const Cooled damped = cool_with_damping(file, "0.3", relaxation, dir);
    CHECK(damped.broken > 0);
    CHECK(damped.warning_steps == 0);
    CHECK(damped.quasi_static.empty());
  }
  fs::remove_all(dir);
}

// The small scenario's cooling with guards.cracking_kinetic_ratio set to `threshold` (text, as
// the scenario writes it): the cracking warnings logged and the largest cracking_kinetic_ratio
// output after any step.
struct Cracking {
  std::vector<std::string> warnings;
  double largest = 0;
};
Cracking cool_guarded(const fs::path& file, const std::string& threshold, const fs::path& dir) {
  std::ifstream in(kSmallScenario);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::create_directories(dir);
  const fs::path scenario = dir / "cracking_guard.yaml";
  const std::string off = "cracking_kinetic_ratio: inf";  // small.yaml's
  REQUIRE(text.find(off) != std::string::npos);
  std::string guarded = text;
  guarded.replace(guarded.find(off), off.size(), "cracking_kinetic_ratio: " + threshold);
  std::ofstream(scenario) << guarded;
  auto fmu = Fmu::open(file);
  Settings s;
  s.scenario = scenario.string();
  auto inst = start(*fmu, "cracking " + threshold, s);
  const std::uint32_t ratio = vr_of(*fmu, "cracking_kinetic_ratio");
  Cracking c;
  cool_in_steps(*inst, vr_of(*fmu, "T"), [&](auto) {
    double x = 0;
    REQUIRE(inst->get_real(ratio, x) == kOK);
    c.largest = std::max(c.largest, x);
  });
  for (const auto& r : inst->log())
    if (r.status == kWarning && r.category == "logStatusWarning" &&
        r.message.find("guards.cracking_kinetic_ratio") != std::string::npos)
      c.warnings.push_back(r.message);
  return c;
}

// The mean K / U after the first break (the output cracking_kinetic_ratio) judged against
// guards.cracking_kinetic_ratio: at the largest mean the cooling reached, silent; far below it,
// one warning in the log, naming the FMU's parameter; the guard reads the state only.
void cracking_guard(const fs::path& file) {
  const fs::path dir = fs::temp_directory_path() / ("thermodem-fmi-cracking-" + file.stem().string());
  const Cracking off = cool_guarded(file, "inf", dir);
  REQUIRE(off.largest > 0);  // the cooling cracks the sample
  CHECK(off.warnings.empty());
  const Cracking at = cool_guarded(file, dem::shortest_text(off.largest), dir);
  CHECK(at.warnings.empty());
  CHECK(at.largest == off.largest);
  const Cracking below = cool_guarded(file, "1e-12", dir);
  REQUIRE(below.warnings.size() == 1);  // once, not at every step
  CHECK_THAT(below.warnings[0], Contains("lower the parameter max_dT_per_iteration") &&
                                    Contains("since its first break"));
  CHECK(below.largest == off.largest);
  fs::remove_all(dir);
}

// The small scenario with its glass read from `material` (a file of scenarios/materials/) under
// failure.rule softening: the scenario's own guard (dem::calibration_warnings) logs a Warning at
// the build, naming the file and the key, when the file's sigma_f_mu_Pa was calibrated under
// another rule; the initialization answers OK (the state is usable).
std::vector<std::string> rule_warnings(const fs::path& file, const std::string& material, const fs::path& dir) {
  std::ifstream in(kSmallScenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t from = text.find("  matrix: {name: glass"), to = text.find("  inclusion:");
  REQUIRE(from != std::string::npos);
  REQUIRE(to > from);
  text.replace(from, to - from, "  matrix: {file: " + material + "}\n");
  fs::create_directories(dir);
  const fs::path scenario = dir / "rule.yaml";
  std::ofstream(scenario) << text << "failure: {rule: softening}\n";
  auto fmu = Fmu::open(file);
  Settings s;
  s.scenario = scenario.string();
  auto inst = start(*fmu, "rule", s);
  std::vector<std::string> found;
  for (const auto& r : inst->log())
    if (r.status == kWarning && r.category == "logStatusWarning") found.push_back(r.message);
  return found;
}

void rule_guard(const fs::path& file) {
  const fs::path dir = fs::temp_directory_path() / ("thermodem-fmi-rule-" + file.stem().string());
  const std::string materials = THERMODEM_SOURCE_DIR "/scenarios/materials/";
  const std::vector<std::string> paper = rule_warnings(file, materials + "glass.yaml", dir);
  REQUIRE(paper.size() == 1);
  CHECK_THAT(paper[0], Contains("materials.matrix: " + materials + "glass.yaml") &&
                           Contains("calibration.failure_rule") && Contains("under failure rule 'paper'") &&
                           Contains("failure.rule is 'softening'") &&
                           Contains("(" + materials + "glass_softening.yaml)"));
  CHECK(rule_warnings(file, materials + "glass_softening.yaml", dir).empty());
  fs::remove_all(dir);
}

}  // namespace

TEST_CASE("FMI 2 a glass calibrated under the paper's rule run under the softening rule warns at the build",
          "[fmi][guards]") {
  rule_guard(kFmu2);
}
TEST_CASE("FMI 3 a glass calibrated under the paper's rule run under the softening rule warns at the build",
          "[fmi][guards]") {
  rule_guard(kFmu3);
}

TEST_CASE("FMI 2 a stepped cooling whose K / U after its first break exceeds guards.cracking_kinetic_ratio warns once",
          "[fmi][guards]") {
  cracking_guard(kFmu2);
}
TEST_CASE("FMI 3 a stepped cooling whose K / U after its first break exceeds guards.cracking_kinetic_ratio warns once",
          "[fmi][guards]") {
  cracking_guard(kFmu3);
}

TEST_CASE("FMI 2 a stepped cracking cooling without damping warns once, naming integrator.local_damping",
          "[fmi][guards]") {
  stepped_damage_guard(kFmu2);
}
TEST_CASE("FMI 3 a stepped cracking cooling without damping warns once, naming integrator.local_damping",
          "[fmi][guards]") {
  stepped_damage_guard(kFmu3);
}

TEST_CASE("FMI 2 doStep runs the physics guards: Error on a NaN or escaped state, set-state recovers",
          "[fmi][guards]") {
  guarded_steps(kFmu2);
}
TEST_CASE("FMI 3 doStep runs the physics guards: Error on a NaN or escaped state, set-state recovers",
          "[fmi][guards]") {
  guarded_steps(kFmu3);
}
