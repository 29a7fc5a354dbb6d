// The FMUs in the stepper's thermal mode (tests/fmi/data/small_thermal.yaml): a quench driven
// through T_inf and h as fmusim 0.0.39 drives it (fmi_wrapper/README.md "Checked with fmusim":
// each step's inputs at its start, linear between the input file's rows, a repeated time a
// jump; a state saved at the end of a first run continued in a fresh instance); mid-quench
// states through Get/Set and Serialize/DeSerialize continue bit for bit (the temperature
// field, the positions and every output); the faces' own inputs T_inf_<face> and h_<face>.
#include "fmi/fmi_support.hpp"
#include "fmu/snapshot.hpp"
#include "support/cli.hpp"

#include <cstring>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {

const std::string kThermalScenario = THERMODEM_SOURCE_DIR "/tests/fmi/data/small_thermal.yaml";
constexpr double kInterval = 1.0 / 16, kHalf = 0.25, kStop = 0.5;  // master steps of 4 thermal steps

// fmusim's input file of the README (quench.csv): hot surroundings until 0.125 s, then water at
// 293.15 K whose h rises from 1e4 to 1e5 W/(m2.K) by 0.5 s.
struct Row {
  double t, T_inf, h;
};
const std::vector<Row> kQuench = {{0, 723.15, 1e4}, {0.125, 723.15, 1e4}, {0.125, 293.15, 1e4}, {0.5, 293.15, 1e5}};

// The input at t as fmusim's FMIApplyInput computes it after an event: the last row at or
// before t, then linear towards the next, in its order of operations.
double input_at(double t, double Row::*x) {
  std::size_t row = 0;
  while (row + 1 < kQuench.size() && !(kQuench[row + 1].t > t)) ++row;
  if (row + 1 >= kQuench.size()) return kQuench[row].*x;
  const Row &a = kQuench[row], &b = kQuench[row + 1];
  return a.*x + (t - a.t) * (b.*x - a.*x) / (b.t - a.t);
}

// Every output, bit for bit comparable.
std::vector<double> all_outputs(Instance& in) {
  std::vector<double> out;
  for (const fmi_master::ModelVariable& v : in.fmu().model().variables) {
    if (v.causality != "output") continue;
    if (v.type == fmi_master::VarType::real) {
      double x = 0;
      REQUIRE(in.get_real(v.vr, x) == kOK);
      out.push_back(x);
    } else {
      std::int32_t x = 0;
      REQUIRE(in.get_integer(v.vr, x) == kOK);
      out.push_back(x);
    }
  }
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

std::unique_ptr<Instance> thermal_instance(Fmu& f, const std::string& name) {
  auto in = f.instantiate(name);
  REQUIRE(in->set_string(vr_of(f, "scenario"), kThermalScenario) == kOK);
  REQUIRE(in->set_integer(vr_of(f, "threads"), 1) == kOK);
  return in;
}

void set(Instance& in, const std::string& name, double x) {
  INFO(name << " = " << x);
  REQUIRE(in.set_real(vr_of(in.fmu(), name), x) == kOK);
}

// fmusim's loop from t to t_end: the inputs at each step's start, then the step; the outputs
// after each step.
std::vector<std::vector<double>> quench(Instance& in, double& t, double t_end) {
  std::vector<std::vector<double>> rows;
  while (t < t_end) {
    set(in, "T_inf", input_at(t, &Row::T_inf));
    set(in, "h", input_at(t, &Row::h));
    INFO("t = " << t);
    REQUIRE(in.do_step(t, kInterval) == kOK);
    t += kInterval;
    rows.push_back(all_outputs(in));
  }
  return rows;
}

std::unique_ptr<Instance> started(Fmu& f, const std::string& name) {
  auto in = thermal_instance(f, name);
  REQUIRE(in->enter_initialization(0.0, kStop) == kOK);
  set(*in, "T_inf", input_at(0, &Row::T_inf));
  set(*in, "h", input_at(0, &Row::h));
  REQUIRE(in->exit_initialization() == kOK);
  return in;
}

// The engine state inside a serialized FMU state: its field and positions.
dem::EngineState engine_of(const std::vector<std::uint8_t>& bytes) {
  const thermodem::fmu::Snapshot s =
      thermodem::fmu::deserialize_snapshot(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
  REQUIRE(s.checkpoint);
  return s.checkpoint->engine;
}

std::vector<std::uint8_t> serialized(Instance& in) {
  void* s = nullptr;
  REQUIRE(in.get_state(&s) == kOK);
  std::vector<std::uint8_t> bytes;
  REQUIRE(in.serialize_state(s, bytes) == kOK);
  REQUIRE(in.free_state(&s) == kOK);
  return bytes;
}

void same_engine(const dem::EngineState& a, const dem::EngineState& b) {
  REQUIRE(a.temperature_field_K.size() == 300);
  CHECK(same_bits(a.temperature_field_K, b.temperature_field_K));
  CHECK(same_bits(a.elements.position.x, b.elements.position.x));
  CHECK(same_bits(a.elements.position.y, b.elements.position.y));
  CHECK(same_bits(a.elements.position.z, b.elements.position.z));
}

void quench_through_states(const fs::path& file) {
  auto fmu = Fmu::open(file);
  // The uninterrupted quench.
  auto whole = started(*fmu, "whole");
  double t = 0;
  const auto first_half = quench(*whole, t, kHalf);
  const auto reference = quench(*whole, t, kStop);
  const std::vector<std::uint8_t> end = serialized(*whole);
  {
    // What a quench is: heat left through x_minus and x_plus, so the field spans T_inf .. T0
    // and the faces' mean is below the mean, which is below the start.
    const std::vector<double> o = all_outputs(*whole);
    double T_mean = 0, T_min = 0, T_max = 0, T_face = 0;
    REQUIRE(whole->get_real(vr_of(*fmu, "T_mean"), T_mean) == kOK);
    REQUIRE(whole->get_real(vr_of(*fmu, "T_min"), T_min) == kOK);
    REQUIRE(whole->get_real(vr_of(*fmu, "T_max"), T_max) == kOK);
    REQUIRE(whole->get_real(vr_of(*fmu, "T_face_mean"), T_face) == kOK);
    CHECK(T_mean < 723.15);
    CHECK(T_min >= 293.15);
    CHECK(T_max <= 723.15);
    CHECK(T_face < T_mean);
  }

  // Get at 0.25 s, go on, set it back: the second half again, bit for bit.
  auto a = started(*fmu, "a");
  t = 0;
  CHECK(quench(*a, t, kHalf) == first_half);
  void* s = nullptr;
  REQUIRE(a->get_state(&s) == kOK);
  CHECK(quench(*a, t, kStop) == reference);
  REQUIRE(a->set_state(s) == kOK);
  t = kHalf;
  CHECK(quench(*a, t, kStop) == reference);
  same_engine(engine_of(serialized(*a)), engine_of(end));

  // Serialized at 0.25 s, deserialized into a fresh instance (no setup or initialization
  // calls, as fmusim's --initial-fmu-state-file): the second half, the same final state.
  REQUIRE(a->set_state(s) == kOK);
  std::vector<std::uint8_t> middle;
  REQUIRE(a->serialize_state(s, middle) == kOK);
  REQUIRE(a->free_state(&s) == kOK);
  auto b = fmu->instantiate("b");
  REQUIRE(b->deserialize_state(middle, &s) == kOK);
  REQUIRE(b->set_state(s) == kOK);
  REQUIRE(b->free_state(&s) == kOK);
  t = kHalf;
  CHECK(quench(*b, t, kStop) == reference);
  const std::vector<std::uint8_t> b_end = serialized(*b);
  same_engine(engine_of(b_end), engine_of(end));
  CHECK(b_end == end);  // and every other byte: settings, inputs, the history's digest
}

}  // namespace

TEST_CASE("FMI 2 thermal quench: GetFMUstate/SetFMUstate and a serialized state continue bit for bit", "[fmi][thermal]") {
  quench_through_states(kFmu2);
}
TEST_CASE("FMI 3 thermal quench: GetFMUState/SetFMUState and a serialized state continue bit for bit", "[fmi][thermal]") {
  quench_through_states(kFmu3);
}

// The faces' own inputs: the value references of variables.hpp; a face following T_inf and h
// (the start values) or given their values is the same quench, to the bit, whether it is set or
// not; another value on x_plus changes the quench; a value of its own on a face the scenario does
// not list, a negative h or a non-finite T_inf is refused with the reason logged.
TEST_CASE("FMU face inputs: stated precedence over T_inf and h, refused where they act on nothing", "[fmi][thermal]") {
  for (const fs::path& file : {kFmu2, kFmu3}) {
    INFO(file.filename());
    auto fmu = Fmu::open(file);
    const char* faces[] = {"x_minus", "x_plus", "y_minus", "y_plus", "z_minus", "z_plus"};
    for (int f = 0; f < 6; ++f) {
      CHECK(vr_of(*fmu, std::string("T_inf_") + faces[f]) == 40u + f);
      CHECK(vr_of(*fmu, std::string("h_") + faces[f]) == 46u + f);
      CHECK(*fmu->model().find(std::string("T_inf_") + faces[f])->start == "0");
      CHECK(*fmu->model().find(std::string("h_") + faces[f])->start == "-1");
    }
    auto all = started(*fmu, "all");
    double t = 0;
    const auto reference = quench(*all, t, kHalf);

    auto own = started(*fmu, "own");  // x_minus given T_inf's and h's values, x_plus following
    double t2 = 0;
    std::vector<std::vector<double>> rows;
    while (t2 < kHalf) {
      set(*own, "T_inf_x_minus", input_at(t2, &Row::T_inf));
      set(*own, "h_x_minus", input_at(t2, &Row::h));
      set(*own, "T_inf_y_plus", 0);  // the follow values are taken on any face
      set(*own, "h_y_plus", -1);
      auto step = quench(*own, t2, t2 + kInterval);
      rows.push_back(step.back());
    }
    CHECK(rows == reference);

    // x_plus insulated by its own h = 0: less heat leaves, the mean stays warmer.
    auto half = started(*fmu, "half");
    set(*half, "h_x_plus", 0);
    double t3 = 0;
    const auto insulated = quench(*half, t3, kHalf);
    double T_all = 0, T_half = 0;
    REQUIRE(all->get_real(vr_of(*fmu, "T_mean"), T_all) == kOK);
    REQUIRE(half->get_real(vr_of(*fmu, "T_mean"), T_half) == kOK);
    CHECK(T_half > T_all);
    // The face's own inputs come with its state into a fresh instance.
    const std::vector<std::uint8_t> bytes = serialized(*half);
    auto back = fmu->instantiate("back");
    void* s = nullptr;
    REQUIRE(back->deserialize_state(bytes, &s) == kOK);
    REQUIRE(back->set_state(s) == kOK);
    REQUIRE(back->free_state(&s) == kOK);
    double h_x_plus = 1;
    REQUIRE(back->get_real(vr_of(*fmu, "h_x_plus"), h_x_plus) == kOK);
    CHECK(h_x_plus == 0);
    double t4 = kHalf, t5 = kHalf;
    CHECK(quench(*back, t4, kStop) == quench(*half, t5, kStop));

    // Refused, the reason logged, the instance unharmed.
    const auto refused = [&](Instance& in, const std::string& name, double x, const std::string& why) {
      INFO(name << " = " << x);
      CHECK(in.set_real(vr_of(*fmu, name), x) == kError);
      INFO(in.last_error());
      CHECK(logged(in, why));
    };
    refused(*all, "T_inf_y_plus", 300, "T_inf_y_plus: face y_plus is not in convection (the scenario's "
                                       "stepper.thermal.faces lists x_minus, x_plus)");
    refused(*all, "h_z_minus", 10, "h_z_minus: face z_minus is not in convection");
    refused(*all, "h_x_minus", -2, "h_x_minus must be >= 0 W/(m2.K), or -1 to follow h, got -2");
    refused(*all, "T_inf_x_plus", -5, "T_inf_x_plus must be > 0 K, or 0 to follow T_inf, got -5");
    refused(*all, "T_inf_x_plus", NAN, "T_inf_x_plus must be finite");
    refused(*all, "h", -1, "h must be >= 0 W/(m2.K), got -1");
    CHECK(all->set_real(52, 1.0) == kError);  // no face 6
    CHECK(logged(*all, "unknown value reference 52"));
    REQUIRE(all->do_step(kHalf, kInterval) == kOK);

    // Set before the sample exists, a face not listed is refused when the stepper is built.
    auto early = thermal_instance(*fmu, "early");
    REQUIRE(early->set_real(vr_of(*fmu, "h_y_minus"), 5.0) == kOK);
    REQUIRE(early->enter_initialization(0.0, kStop) == kOK);
    CHECK(early->exit_initialization() == kError);
    CHECK(logged(*early, "h_y_minus: face y_minus is not in convection"));
    REQUIRE(early->set_real(vr_of(*fmu, "h_y_minus"), -1.0) == kOK);
    CHECK(early->exit_initialization() == kOK);

    // In uniform mode no face exchanges heat: only the follow values.
    auto uniform = start(*fmu, "uniform");
    refused(*uniform, "h_x_minus", 10, "h_x_minus: the stepper is in uniform mode");
    CHECK(uniform->set_real(vr_of(*fmu, "h_x_minus"), -1.0) == kOK);
  }
}

TEST_CASE("thermodem cosim: a face input the scenario refuses is bad input, exit 2 naming it", "[fmi][thermal]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-face-cosim");
  dem::testing::write_text(dir / "quench.csv", "time [s],T_inf [K],h_y_plus [W/(m2.K)]\n0,293.15,1e4\n0.125,293.15,1e4\n");
  const auto r = dem::testing::run_cli("cosim '" + kFmu2.string() + "' --schedule quench.csv --step 0.0625 --set scenario=" +
                                           kThermalScenario + " --out out",
                                       dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("h_y_plus: face y_plus is not in convection") != std::string::npos);
}
