// FMI 2 and FMI 3 through dlopen of the built .fmu archives: lifecycle, reset, misuse,
// agreement with `thermodem run`, independence of instances.
#include "fmi/fmi_support.hpp"
#include "support/cli.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {

void lifecycle(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  REQUIRE(fmu->version() == version);
  CHECK(fmu->missing_functions().empty());  // every function of the version is exported
  CHECK(fmu->model().can_get_and_set_state);
  CHECK(fmu->model().can_serialize_state);

  auto in = instantiate(*fmu, "life");
  // Parameters of every declared type read back after initialization.
  REQUIRE(in->set_string(vr_of(*fmu, "boundary"), "free") == kOK);
  REQUIRE(in->set_real(vr_of(*fmu, "T"), 723.15) == kOK);
  REQUIRE(in->enter_initialization(0.0, 430.0) == kOK);
  std::int32_t bonds = 0;
  REQUIRE(in->get_integer(vr_of(*fmu, "bonds"), bonds) == kOK);  // initial unknowns in initialization mode
  CHECK(bonds > 500);
  REQUIRE(in->exit_initialization() == kOK);
  std::string s;
  REQUIRE(in->get_string(vr_of(*fmu, "scenario"), s) == kOK);
  CHECK(s == kSmallScenario);
  double x = 0;
  REQUIRE(in->get_real(vr_of(*fmu, "max_dT_per_iteration"), x) == kOK);
  CHECK(x == 0.5);
  std::int32_t k = 0;
  REQUIRE(in->get_integer(vr_of(*fmu, "relax_max_iterations"), k) == kOK);
  CHECK(k == 200);

  double t = 0;
  const auto first = cool(*in, t, 43.0, 129.0);  // three steps, variable sizes are fine too
  REQUIRE(first.size() == 3);
  CHECK(first.back().reals[7] == Approx(cooling_T(129.0)));  // T_sample
  CHECK(first.back().reals[3] < 0);                            // the sample shrinks as it cools
  REQUIRE(in->set_real(vr_of(*fmu, "T"), cooling_T(150.0)) == kOK);
  REQUIRE(in->do_step(129.0, 21.0) == kOK);
  REQUIRE(in->terminate() == kOK);
  REQUIRE(in->get_real(vr_of(*fmu, "sigma_xx"), x) == kOK);  // outputs readable after terminate

  // Reset: back to instantiated with the start values; the same run again gives the same bits.
  REQUIRE(in->reset() == kOK);
  CHECK(in->do_step(0.0, 1.0) == kError);
  REQUIRE(in->get_real(vr_of(*fmu, "max_dT_per_iteration"), x) == kError);  // no get while instantiated
  REQUIRE(in->set_string(vr_of(*fmu, "scenario"), kSmallScenario) == kOK);
  REQUIRE(in->set_real(vr_of(*fmu, "max_dT_per_iteration"), 0.5) == kOK);
  REQUIRE(in->set_integer(vr_of(*fmu, "relax_max_iterations"), 200) == kOK);
  REQUIRE(in->set_string(vr_of(*fmu, "relaxation"), "every_step") == kOK);
  REQUIRE(in->enter_initialization(0.0, 430.0) == kOK);
  REQUIRE(in->exit_initialization() == kOK);
  t = 0;
  CHECK(cool(*in, t, 43.0, 129.0) == first);
  REQUIRE(in->terminate() == kOK);
}

// history.csv of `thermodem run`: the recorded outputs of each advance.
std::vector<std::vector<double>> read_history(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(r);
  }
  return rows;
}

void misuse(const fs::path& file) {
  auto fmu = Fmu::open(file);
  auto in = instantiate(*fmu, "misuse");
  const std::uint32_t T = vr_of(*fmu, "T"), sigma = vr_of(*fmu, "sigma_xx"), dT = vr_of(*fmu, "max_dT_per_iteration");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double x = 0;
  // Wrong state.
  CHECK(in->do_step(0.0, 1.0) == kError);
  CHECK(logged(*in, "not allowed in state Instantiated"));
  CHECK(in->exit_initialization() == kError);
  CHECK(in->get_real(sigma, x) == kError);
  CHECK(in->terminate() == kError);
  // Unknown references, wrong types, bad values.
  CHECK(in->set_real(999, 1.0) == kError);
  CHECK(logged(*in, "unknown value reference 999"));
  CHECK(in->set_integer(T, 3) == kError);
  CHECK(logged(*in, "is of type Real/Float64"));
  CHECK(in->set_real(T, nan) == kError);
  CHECK(logged(*in, "T must be finite"));
  CHECK(in->set_real(T, -5.0) == kError);
  CHECK(logged(*in, "T must be > 0 K"));
  CHECK(in->set_real(vr_of(*fmu, "eps_xx_imposed"), 0.5) == kError);
  CHECK(in->set_real(dT, 0.0) == kError);
  CHECK(in->set_string(vr_of(*fmu, "boundary"), "glued") == kError);
  CHECK(logged(*in, "boundary must be 'free' or 'imposed_strain'"));
  CHECK(in->set_string(vr_of(*fmu, "relaxation"), "kinetic") == kError);
  CHECK(logged(*in, "relaxation must be 'none', 'hold' or 'every_step'"));
  CHECK(in->set_real(vr_of(*fmu, "relax_sigma_tolerance"), 0.0) == kError);
  CHECK(logged(*in, "relax_sigma_tolerance must be > 0 Pa"));
  CHECK(in->set_real(vr_of(*fmu, "relax_eps_tolerance"), -1e-9) == kError);
  CHECK(in->set_real(sigma, 1.0) == kError);
  CHECK(logged(*in, "is an output"));
  CHECK(in->set_integer(vr_of(*fmu, "threads"), -1) == kError);
  // Bad experiment times (fmi2SetupExperiment, fmi3EnterInitializationMode): refused, and the
  // instance stays in Instantiated.
  CHECK(in->enter_initialization(nan, 430.0) == kError);
  CHECK(logged(*in, "startTime must be finite, got nan"));
  CHECK(in->enter_initialization(10.0, 5.0) == kError);
  CHECK(logged(*in, "stopTime 5 before startTime"));
  CHECK(in->exit_initialization() == kError);

  // A scenario that does not exist: exit initialization fails, names the file, and the
  // instance is still usable once the parameter is fixed.
  REQUIRE(in->set_string(vr_of(*fmu, "scenario"), "/nonexistent/scenario.yaml") == kOK);
  REQUIRE(in->enter_initialization(0.0, 430.0) == kOK);
  CHECK(in->enter_initialization(0.0, 430.0) == kError);
  CHECK(in->exit_initialization() == kError);
  CHECK(logged(*in, "/nonexistent/scenario.yaml"));
  REQUIRE(in->set_string(vr_of(*fmu, "scenario"), kSmallScenario) == kOK);
  REQUIRE(in->exit_initialization() == kOK);

  // Step mode: parameters fixed, bad steps refused.
  CHECK(in->set_real(dT, 0.1) == kError);
  CHECK(logged(*in, "not allowed in state StepMode"));
  CHECK(in->do_step(0.0, -1.0) == kError);
  CHECK(logged(*in, "communicationStepSize must be finite and >= 0"));
  CHECK(in->do_step(0.0, nan) == kError);
  CHECK(in->do_step(5.0, 1.0) == kError);
  CHECK(logged(*in, "is not the FMU's time"));
  CHECK(in->set_real(T, nan) == kError);
  // A call refused on its second value leaves its first unset too: an erroneous call changes nothing.
  double T_before = 0;
  REQUIRE(in->get_real(T, T_before) == kOK);
  const std::uint32_t two[2] = {T, T};
  const double values[2] = {T_before - 1.0, -1.0};
  if (fmu->version() == 2) CHECK(fmu->fmi2().fmi2SetReal(in->handle(), two, 2, values) == fmi2Error);
  else CHECK(fmu->fmi3().fmi3SetFloat64(in->handle(), two, 2, values, 2) == fmi3Error);
  CHECK(logged(*in, "T must be > 0 K, got -1"));
  REQUIRE(in->get_real(T, x) == kOK);
  CHECK(x == T_before);
  std::int32_t i = 0;
  const std::uint32_t unknown = 4242;
  if (fmu->version() == 2) {
    CHECK(fmu->fmi2().fmi2GetInteger(in->handle(), &unknown, 1, &i) == fmi2Error);
    CHECK(fmu->fmi2().fmi2SetTime(in->handle(), 1.0) == fmi2Error);
    CHECK(logged(*in, "Model Exchange is not supported"));
    CHECK(fmu->fmi2().fmi2GetDirectionalDerivative(in->handle(), &sigma, 1, &T, 1, &x, &x) == fmi2Error);
    CHECK(fmu->fmi2().fmi2CancelStep(in->handle()) == fmi2Error);
    fmi2FMUstate bogus = &x;
    CHECK(fmu->fmi2().fmi2SetFMUstate(in->handle(), bogus) == fmi2Error);
    CHECK(logged(*in, "is not a live state of instance 'misuse'"));
    const char junk[] = "certainly not an FMU state";
    fmi2FMUstate s = nullptr;
    CHECK(fmu->fmi2().fmi2DeSerializeFMUstate(in->handle(), junk, sizeof junk, &s) == fmi2Error);
    CHECK(logged(*in, "not a thermodem FMU state"));
  } else {
    CHECK(fmu->fmi3().fmi3GetInt32(in->handle(), &unknown, 1, &i, 1) == fmi3Error);
    CHECK(fmu->fmi3().fmi3GetInt32(in->handle(), &T, 1, &i, 2) == fmi3Error);
    float f = 0;
    CHECK(fmu->fmi3().fmi3GetFloat32(in->handle(), &T, 1, &f, 1) == fmi3Error);
    CHECK(logged(*in, "this FMU has no Float32 variables"));
    CHECK(fmu->fmi3().fmi3EnterEventMode(in->handle()) == fmi3Error);
    CHECK(logged(*in, "event mode is not supported"));
    CHECK(fmu->fmi3().fmi3SetTime(in->handle(), 1.0) == fmi3Error);
    CHECK(fmu->fmi3().fmi3EnterConfigurationMode(in->handle()) == fmi3Error);
    CHECK(fmu->fmi3().fmi3ActivateModelPartition(in->handle(), 1, 0.0) == fmi3Error);
    const fmi3Byte junk[] = "certainly not an FMU state";
    fmi3FMUState s = nullptr;
    CHECK(fmu->fmi3().fmi3DeserializeFMUState(in->handle(), junk, sizeof junk, &s) == fmi3Error);
    CHECK(logged(*in, "not a thermodem FMU state"));
  }
  // Still usable: a step, terminate, then nothing more but free.
  REQUIRE(in->set_real(T, 722.15) == kOK);
  REQUIRE(in->do_step(0.0, 1.0) == kOK);
  REQUIRE(in->terminate() == kOK);
  CHECK(in->terminate() == kError);
  CHECK(in->do_step(1.0, 1.0) == kError);
  CHECK(logged(*in, "not allowed in state Terminated"));
  // Every error above came with a message in logStatusError.
  std::size_t errors = 0;
  for (const auto& r : in->log()) {
    if (r.status >= kError) {
      ++errors;
      CHECK(r.category == "logStatusError");
      CHECK(!r.message.empty());
    }
  }
  CHECK(errors >= 20);
}

std::string last;
void fmi2_log(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String format, ...) {
  char buf[2048];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  last = buf;
}

}  // namespace

TEST_CASE("FMI 2 full lifecycle through dlopen of thermodem.fmu", "[fmi]") { lifecycle(kFmu2, 2); }
TEST_CASE("FMI 3 full lifecycle through dlopen of thermodem-fmi3.fmu", "[fmi]") { lifecycle(kFmu3, 3); }
TEST_CASE("FMI 2 misuse answers fmi2Error with a logged reason", "[fmi]") { misuse(kFmu2); }
TEST_CASE("FMI 3 misuse answers fmi3Error with a logged reason", "[fmi]") { misuse(kFmu3); }

TEST_CASE("FMI instantiate refuses a wrong GUID or token and Model Exchange with a logged reason", "[fmi]") {
  auto f2 = Fmu::open(kFmu2);
  fmi2CallbackFunctions cb{};
  cb.logger = &fmi2_log;
  cb.allocateMemory = std::calloc;
  cb.freeMemory = std::free;
  CHECK(f2->fmi2().fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", "file:///tmp", &cb, fmi2False, fmi2False) ==
        nullptr);
  CHECK(last.find("GUID") != std::string::npos);
  last.clear();
  CHECK(f2->fmi2().fmi2Instantiate("x", fmi2ModelExchange, f2->model().token.c_str(), "file:///tmp", &cb, fmi2False,
                                   fmi2False) == nullptr);
  CHECK(last.find("Model Exchange is not supported") != std::string::npos);

  auto f3 = Fmu::open(kFmu3);
  static std::string last3;
  auto log3 = [](fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String m) { last3 = m; };
  CHECK(f3->fmi3().fmi3InstantiateCoSimulation("x", "{wrong}", "/tmp/", false, false, false, false, nullptr, 0, nullptr,
                                               log3, nullptr) == nullptr);
  CHECK(last3.find("instantiationToken") != std::string::npos);
  last3.clear();
  CHECK(f3->fmi3().fmi3InstantiateModelExchange("x", f3->model().token.c_str(), "/tmp/", false, false, nullptr, log3) ==
        nullptr);
  CHECK(last3.find("Model Exchange is not supported") != std::string::npos);
}

TEST_CASE("FMU cooling 450 to 20 C matches thermodem run of the same scenario bit for bit", "[fmi]") {
  // Tolerance: none. The FMU and the schedule stage build the same sample (one shared setup
  // library), use the same stepper settings and feed T at the end of each step.
  const fs::path dir = dem::testing::scratch_dir("fmi-vs-run");
  const auto r = dem::testing::run_cli("run '" + kSmallScenario + "' --out run", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto history = read_history(dir / "run" / "history.csv");
  REQUIRE(history.size() == 10);
  for (const fs::path& file : {kFmu2, kFmu3}) {
    auto fmu = Fmu::open(file);
    auto in = start(*fmu, "cool");
    double t = 0;
    const auto out = cool(*in, t, 43.0);
    REQUIRE(out.size() == history.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      const auto& h = history[k];  // stage, dt, input T, time, iteration, T, sigma x3, eps x3, broken, S_c, bonds
      CHECK(out[k].t == h[3]);
      CHECK(out[k].ints[2] == static_cast<std::int32_t>(h[4]));
      CHECK(out[k].reals[7] == h[5]);
      for (int a = 0; a < 3; ++a) {
        CHECK(out[k].reals[a] == h[6 + a]);
        CHECK(out[k].reals[3 + a] == h[9 + a]);
      }
      CHECK(out[k].ints[0] == static_cast<std::int32_t>(h[12]));
      CHECK(out[k].reals[8] == h[13]);  // the crack surface per volume [1/m]
      CHECK(out[k].ints[1] == static_cast<std::int32_t>(h[14]));
    }
    CHECK(out.back().ints[0] > 0);  // the cooling cracks the sample
    CHECK(out.back().reals[6] == Approx(static_cast<double>(out.back().ints[0]) / out.back().ints[1]));
    CHECK(out.back().reals[8] > 0);
    REQUIRE(in->terminate() == kOK);
  }
}

TEST_CASE("Two FMU instances in one process with different seeds stay independent", "[fmi][slow]") {
  for (const fs::path& file : {kFmu2, kFmu3}) {
    auto fmu = Fmu::open(file);
    Settings s1, s2;
    s1.seed = 1;
    s2.seed = 2;
    auto a = start(*fmu, "a", s1);
    auto b = start(*fmu, "b", s2);
    std::vector<Outputs> oa, ob;
    double ta = 0, tb = 0;
    while (ta < 430.0 - 1e-6) {  // interleaved steps
      const auto x = cool(*a, ta, 43.0, std::min(430.0, ta + 43.0));
      const auto y = cool(*b, tb, 43.0, std::min(430.0, tb + 43.0));
      oa.insert(oa.end(), x.begin(), x.end());
      ob.insert(ob.end(), y.begin(), y.end());
    }
    b.reset();  // freeing one leaves the other alone
    auto solo = start(*fmu, "solo", s1);
    double t = 0;
    CHECK(cool(*solo, t, 43.0) == oa);
    CHECK(oa.back().ints[1] != ob.back().ints[1]);  // another packing: another bond count
  }
}

TEST_CASE("FMU as a constitutive point: imposed strain in and stress out", "[fmi]") {
  for (const fs::path& file : {kFmu2, kFmu3}) {
    auto fmu = Fmu::open(file);
    auto in = instantiate(*fmu, "strain");
    REQUIRE(in->set_string(vr_of(*fmu, "boundary"), "imposed_strain") == kOK);
    REQUIRE(in->enter_initialization(0.0, 10.0) == kOK);
    REQUIRE(in->exit_initialization() == kOK);
    REQUIRE(in->set_real(vr_of(*fmu, "eps_xx_imposed"), 1e-4) == kOK);
    REQUIRE(in->do_step(0.0, 1.0) == kOK);
    double eps_xx = 0, eps_yy = 0, sigma_xx = 0, sigma_yy = 0;
    REQUIRE(in->get_real(vr_of(*fmu, "eps_xx"), eps_xx) == kOK);
    REQUIRE(in->get_real(vr_of(*fmu, "eps_yy"), eps_yy) == kOK);
    REQUIRE(in->get_real(vr_of(*fmu, "sigma_xx"), sigma_xx) == kOK);
    REQUIRE(in->get_real(vr_of(*fmu, "sigma_yy"), sigma_yy) == kOK);
    CHECK(eps_xx == Approx(1e-4).epsilon(0.02));
    CHECK(std::fabs(eps_yy) < 1e-6);
    CHECK(sigma_xx > 1e6);                          // pulled along x: tension of the order of E eps
    CHECK(std::fabs(sigma_yy) < 0.5 * sigma_xx);    // held faces across: smaller lateral stress
    REQUIRE(in->terminate() == kOK);
  }
}
