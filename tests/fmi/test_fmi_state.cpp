// FMU states through dlopen: get/set, serialize into a fresh instance (no setup calls),
// damaged bytes, the state handles; and thermodem cosim's states between two processes.
// modelDescription.xml: test_fmi_description.cpp; the thermal mode's states: test_fmi_thermal.cpp.
#include "fmi/fmi_support.hpp"
#include "support/cli.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <fstream>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {

constexpr double kStep = 30.0;  // T(150 s) = 573.15 K = 300 C

void get_set_state(const fs::path& file) {
  auto fmu = Fmu::open(file);
  auto in = start(*fmu, "state");
  double t = 0;
  cool(*in, t, kStep, 150.0);
  double T = 0;
  REQUIRE(in->get_real(vr_of(*fmu, "T_sample"), T) == kOK);
  CHECK(T == Approx(573.15));
  void* s = nullptr;
  REQUIRE(in->get_state(&s) == kOK);
  REQUIRE(s != nullptr);
  const auto first = cool(*in, t, kStep);
  REQUIRE(in->set_state(s) == kOK);
  t = 150.0;
  const auto second = cool(*in, t, kStep);
  CHECK(first.size() == 10);
  CHECK(second == first);
  // The same handle again (GetFMUstate into an existing state overwrites it).
  REQUIRE(in->get_state(&s) == kOK);
  REQUIRE(in->set_state(s) == kOK);
  CHECK(read_outputs(*in, 430.0) == first.back());
  REQUIRE(in->free_state(&s) == kOK);
  CHECK(s == nullptr);
  REQUIRE(in->terminate() == kOK);
}

// Serialize at 300 C, free the instance, deserialize into a fresh one (straight after
// instantiate, no setup or initialization calls) and continue. `into` may be the other version.
void serialize_restore(const fs::path& from, const fs::path& into) {
  auto fa = Fmu::open(from);
  std::vector<std::uint8_t> bytes;
  std::vector<Outputs> reference;
  {
    auto a = start(*fa, "a");
    double t = 0;
    cool(*a, t, kStep, 150.0);
    void* s = nullptr;
    REQUIRE(a->get_state(&s) == kOK);
    REQUIRE(a->serialize_state(s, bytes) == kOK);
    REQUIRE(a->free_state(&s) == kOK);
    reference = cool(*a, t, kStep);
  }  // freed
  CHECK(bytes.size() > 1000);
  auto fb = Fmu::open(into);
  auto b = fb->instantiate("b");
  void* s = nullptr;
  REQUIRE(b->deserialize_state(bytes, &s) == kOK);
  REQUIRE(b->set_state(s) == kOK);
  REQUIRE(b->free_state(&s) == kOK);
  std::string scenario;
  REQUIRE(b->get_string(vr_of(*fb, "scenario"), scenario) == kOK);  // parameters came with the state
  CHECK(scenario == kSmallScenario);
  double t = 150.0;
  CHECK(cool(*b, t, kStep) == reference);
  REQUIRE(b->terminate() == kOK);

  // Damaged, truncated and foreign bytes: an error with a reason, the instance unharmed.
  auto c = fb->instantiate("c");
  for (int k = 0; k < 4; ++k) {
    std::vector<std::uint8_t> bad = bytes;
    std::string fragment;
    if (k == 0) {
      bad[bad.size() / 2] ^= 0x10;
      fragment = "checksum";
    } else if (k == 1) {
      bad.resize(bad.size() - 100);
      fragment = "FMU state";
    } else if (k == 2) {
      bad.assign(bytes.size(), 0x5a);
      fragment = "not a thermodem FMU state";
    } else {
      bad[16] = 9;  // format version 9
      fragment = "format version 9";
    }
    void* x = nullptr;
    CHECK(c->deserialize_state(bad, &x) == kError);
    CHECK(x == nullptr);
    INFO(c->last_error());
    CHECK(logged(*c, fragment));
  }
  REQUIRE(c->deserialize_state(bytes, &s) == kOK);
  REQUIRE(c->set_state(s) == kOK);
  c->free_state(&s);
}

// The raw state functions of either version, so that a test can pass what the master
// library never would.
struct RawStates {
  const Fmu& fmu;
  void* c;
  bool v2() const { return fmu.version() == 2; }
  int get(void** s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2GetFMUstate(c, s)) : static_cast<int>(fmu.fmi3().fmi3GetFMUState(c, s));
  }
  int set(void* s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SetFMUstate(c, s)) : static_cast<int>(fmu.fmi3().fmi3SetFMUState(c, s));
  }
  int free(void** s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2FreeFMUstate(c, s))
                : static_cast<int>(fmu.fmi3().fmi3FreeFMUState(c, s));
  }
  int size(void* s, std::size_t* n) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SerializedFMUstateSize(c, s, n))
                : static_cast<int>(fmu.fmi3().fmi3SerializedFMUStateSize(c, s, n));
  }
  int serialize(void* s, std::vector<std::uint8_t>& out) const {
    out.assign(1 << 20, 0);
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SerializeFMUstate(c, s, reinterpret_cast<char*>(out.data()), out.size()))
                : static_cast<int>(fmu.fmi3().fmi3SerializeFMUState(c, s, out.data(), out.size()));
  }
};

bool warned(const Instance& in, const std::string& fragment) {
  for (const auto& r : in.log())
    if (r.status == fmi_master::kWarning && r.message.find(fragment) != std::string::npos) return true;
  return false;
}

// Every state function refuses `bad` with an error and a reason, and leaves the instance
// working; Free is tried with `bad` both as the state and as the address of one.
void refused_everywhere(Instance& in, const RawStates& raw, void* bad, const std::string& fragment) {
  in.clear_log();
  std::size_t n = 0;
  std::vector<std::uint8_t> bytes;
  CHECK(raw.set(bad) == kError);
  CHECK(raw.size(bad, &n) == kError);
  CHECK(raw.serialize(bad, bytes) == kError);
  void* overwrite = bad;  // GetFMUstate into an existing state
  CHECK(raw.get(&overwrite) == kError);
  CHECK(overwrite == bad);
  void* holder = bad;
  CHECK(raw.free(&holder) == kError);  // the address of a variable holding it
  CHECK(holder == bad);
  INFO(in.last_error());
  CHECK(logged(in, fragment));
}

void state_handles(const fs::path& file) {
  auto fmu = Fmu::open(file);
  Settings small;
  small.relax_max = 20;
  auto a = start(*fmu, "a", small);
  auto b = start(*fmu, "b", small);
  const RawStates ra{*fmu, a->handle()}, rb{*fmu, b->handle()};
  double t = 0;
  cool(*a, t, kStep, 30.0);
  const Outputs at30 = read_outputs(*a, 30.0);

  // The standard's way: the address of the variable; the variable is nulled.
  void* s = nullptr;
  REQUIRE(ra.get(&s) == kOK);
  REQUIRE(s != nullptr);
  CHECK(ra.free(&s) == kOK);
  CHECK(s == nullptr);
  void* null_state = nullptr;
  CHECK(ra.free(&null_state) == kOK);  // a null state is ignored

  // fmusim 0.0.39's way: the state itself. Freed, with a warning; from then on a freed state.
  REQUIRE(ra.get(&s) == kOK);
  void* kept = s;
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(s)) == kOK);  // OK: fmusim stops at a warning status
  CHECK(warned(*a, "state itself"));
  refused_everywhere(*a, ra, kept, "freed already");
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(kept)) == kError);  // the freed state itself, again
  CHECK(logged(*a, "freed already"));

  // A state of another instance: refused by `a`, untouched for `b`.
  void* sb = nullptr;
  REQUIRE(rb.get(&sb) == kOK);
  refused_everywhere(*a, ra, sb, "not a live state of instance 'a' but a state of another instance");
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(sb)) == kError);  // itself: another instance's, not read as an address
  CHECK(logged(*a, "a state of another instance than 'a' itself"));
  std::size_t n = 0;
  CHECK(rb.size(sb, &n) == kOK);
  CHECK(n > 1000);
  CHECK(rb.set(sb) == kOK);
  CHECK(rb.free(&sb) == kOK);

  // Foreign pointers: a buffer of the master's, and one whose first word points at it.
  std::uint64_t junk[8] = {0x5a5a5a5a5a5a5a5aull, 1, 2, 3, 4, 5, 6, 7};
  refused_everywhere(*a, ra, junk, "not a live state");
  void* pointer_to_junk[1] = {junk};
  a->clear_log();
  CHECK(ra.free(reinterpret_cast<void**>(junk)) == kError);  // read as an address: 0x5a5a... is no state
  CHECK(ra.free(reinterpret_cast<void**>(pointer_to_junk)) == kError);
  CHECK(logged(*a, "not a live state"));
  CHECK(ra.set(nullptr) == kError);
  CHECK(logged(*a, "null FMU state"));

  // The instance goes on: a new state restores the step it was taken at.
  s = nullptr;  // it held the state freed by value above
  REQUIRE(ra.get(&s) == kOK);
  cool(*a, t, kStep, 60.0);
  REQUIRE(ra.set(s) == kOK);
  CHECK(read_outputs(*a, 30.0) == at30);
  CHECK(ra.free(&s) == kOK);
  // States still live at FreeInstance are freed with the instance.
  REQUIRE(ra.get(&s) == kOK);
  REQUIRE(a->terminate() == kOK);
  REQUIRE(b->terminate() == kOK);
}

}  // namespace

TEST_CASE("FMI 2 get-state at 300 C then set-state back continues identically", "[fmi]") { get_set_state(kFmu2); }
TEST_CASE("FMI 3 get-state at 300 C then set-state back continues identically", "[fmi]") { get_set_state(kFmu3); }
TEST_CASE("FMI 2 serialized state restores bit-identically into a fresh instance", "[fmi]") {
  serialize_restore(kFmu2, kFmu2);
}
TEST_CASE("FMI 3 serialized state restores bit-identically into a fresh instance", "[fmi]") {
  serialize_restore(kFmu3, kFmu3);
}
TEST_CASE("FMI 3 serialized state restores into an FMI 2 instance of the same build", "[fmi]") {
  serialize_restore(kFmu3, kFmu2);
}

TEST_CASE("FMI 2 FreeFMUstate takes the state or its address, and foreign, other-instance and freed states are refused",
          "[fmi]") {
  state_handles(kFmu2);
}
TEST_CASE("FMI 3 FreeFMUState takes the state or its address, and foreign, other-instance and freed states are refused",
          "[fmi]") {
  state_handles(kFmu3);
}

TEST_CASE("thermodem cosim drives the FMU from a CSV and serializes its state between two processes", "[fmi]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-cosim");
  dem::testing::write_text(dir / "cooling.csv", "time [s],T [K]\n0,723.15\n430,293.15\n");
  const std::string common = " --schedule cooling.csv --step 30 --set scenario=" + kSmallScenario +
                             " --set max_dT_per_iteration=0.5 --set relax_max_iterations=200";
  for (const fs::path& file : {kFmu2, kFmu3}) {
    const std::string tag = file.stem().string();
    auto a = dem::testing::run_cli("cosim '" + file.string() + "'" + common + " --out a-" + tag +
                                       " --serialize-at 150 state-" + tag + ".bin --save-state-at 240 --restore-at 300",
                                   dir);
    INFO(a.out << a.err);
    REQUIRE(a.exit_code == 0);
    const std::string csv = dem::testing::slurp(dir / ("a-" + tag) / "outputs.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    CHECK(header ==
          "time [s],T [K],sigma_xx [Pa],sigma_yy [Pa],sigma_zz [Pa],eps_xx [1],eps_yy [1],eps_zz [1],"
          "broken_bonds [1],bonds [1],damage [1],crack_area_density [1/m],T_sample [K],iterations [1],softening_bonds [1],"
          "cracking_kinetic_ratio [1],T_mean [K],T_min [K],T_max [K],T_face_mean [K],dissipated_crack_area_density [1/m]");
    std::vector<std::string> rows;
    std::stringstream s(csv);
    std::string line;
    std::getline(s, line);
    while (std::getline(s, line)) rows.push_back(line);
    // 0, 30, ..., 300 (11 rows), restored to 240, then 270 ... 430 (7 rows)
    REQUIRE(rows.size() == 11 + 7);
    CHECK(rows[9] == rows[11]);   // 270 s before and after the restore
    CHECK(rows[10] == rows[12]);  // 300 s
    // A second process continues the serialized state of 150 s.
    auto b = dem::testing::run_cli("cosim '" + file.string() + "'" + common + " --out b-" + tag +
                                       " --restore-from state-" + tag + ".bin",
                                   dir);
    INFO(b.out << b.err);
    REQUIRE(b.exit_code == 0);
    std::stringstream sb(dem::testing::slurp(dir / ("b-" + tag) / "outputs.csv"));
    std::vector<std::string> rows_b;
    std::getline(sb, line);
    while (std::getline(sb, line)) rows_b.push_back(line);
    REQUIRE(rows_b.size() == 1 + 10);  // 150 s, then 180 ... 430
    for (std::size_t k = 0; k < 6; ++k) CHECK(rows_b[k] == rows[5 + k]);  // 150 ... 300 s
  }
  // A schedule column that is not an input is refused.
  dem::testing::write_text(dir / "bad.csv", "time [s],Tx [K]\n0,723.15\n10,713.15\n");
  const auto bad = dem::testing::run_cli("cosim '" + kFmu2.string() + "' --schedule bad.csv --step 5 --out bad", dir);
  CHECK(bad.exit_code != 0);
  CHECK(bad.err.find("'Tx' is not an input") != std::string::npos);
}
