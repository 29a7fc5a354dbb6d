// Every exported FMI 2 and FMI 3 function, called through the raw function tables of the
// dlopen'ed FMUs: in every state of an instance (instantiated, initialization mode, step mode,
// terminated), with a null, a freed and a foreign instance pointer, with null arrays, unknown
// value references, the wrong variable type and wrong-size buffers. Each call must answer with a
// status (never crash): OK, Warning or Discard, or Error with its reason in the instance's log;
// never Fatal; and terminate and free must still work afterwards. The tables below are checked
// against the headers' function lists, so that a function added to the FMU without a call here
// fails the test.
#include "fmi/fmi_support.hpp"

#include <cstring>
#include <functional>
#include <set>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kFatal;
using fmi_master::kOK;

namespace {

enum class Phase { instantiated, initialization, stepping, terminated };
constexpr Phase kPhases[] = {Phase::instantiated, Phase::initialization, Phase::stepping, Phase::terminated};

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::instantiated: return "instantiated";
    case Phase::initialization: return "initialization mode";
    case Phase::stepping: return "step mode";
    case Phase::terminated: return "terminated";
  }
  return "?";
}

// A fresh instance of the small scenario brought to phase p.
std::unique_ptr<Instance> at(Fmu& f, Phase p) {
  auto in = instantiate(f, "every");
  if (p == Phase::instantiated) return in;
  REQUIRE(in->enter_initialization(0.0, 430.0) == kOK);
  if (p == Phase::initialization) return in;
  REQUIRE(in->exit_initialization() == kOK);
  if (p == Phase::stepping) return in;
  REQUIRE(in->terminate() == kOK);
  return in;
}

// The value references a call uses: a real input, a real output, an integer output, a string
// parameter, and one no variable has.
struct Refs {
  std::uint32_t T, sigma, bonds, scenario, unknown = 999999;
  explicit Refs(const Fmu& f)
      : T(vr_of(f, "T")), sigma(vr_of(f, "sigma_xx")), bonds(vr_of(f, "bonds")), scenario(vr_of(f, "scenario")) {}
};

// One FMI function called with arguments of the right shape (values that may or may not be
// valid in the instance's state). Returns its status; -1 for the functions without one.
using Call = std::function<int(void* c, const Refs& r)>;
using Table = std::vector<std::pair<std::string, Call>>;

Table fmi2_table(const fmi_master::Fmi2Api& a) {
  static fmi2CallbackFunctions callbacks{};
  return {
      {"fmi2GetTypesPlatform", [&a](void*, const Refs&) { return a.fmi2GetTypesPlatform() ? -1 : kError; }},
      {"fmi2GetVersion", [&a](void*, const Refs&) { return a.fmi2GetVersion() ? -1 : kError; }},
      {"fmi2SetDebugLogging", [&a](void* c, const Refs&) {
         const fmi2String cats[] = {"logStatusError"};
         return int(a.fmi2SetDebugLogging(c, fmi2True, 1, cats));
       }},
      {"fmi2Instantiate", [&a](void*, const Refs&) {  // no callbacks: refused without a crash
         return a.fmi2Instantiate("x", fmi2CoSimulation, "guid", "", &callbacks, fmi2False, fmi2False) ? kFatal : -1;
       }},
      {"fmi2FreeInstance", [](void*, const Refs&) { return -1; }},  // called by every test's end
      {"fmi2SetupExperiment", [&a](void* c, const Refs&) { return int(a.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2True, 430)); }},
      {"fmi2EnterInitializationMode", [&a](void* c, const Refs&) { return int(a.fmi2EnterInitializationMode(c)); }},
      {"fmi2ExitInitializationMode", [&a](void* c, const Refs&) { return int(a.fmi2ExitInitializationMode(c)); }},
      {"fmi2Terminate", [&a](void* c, const Refs&) { return int(a.fmi2Terminate(c)); }},
      {"fmi2Reset", [&a](void* c, const Refs&) { return int(a.fmi2Reset(c)); }},
      {"fmi2GetReal", [&a](void* c, const Refs& r) {
         fmi2Real v[1];
         return int(a.fmi2GetReal(c, &r.sigma, 1, v));
       }},
      {"fmi2GetInteger", [&a](void* c, const Refs& r) {
         fmi2Integer v[1];
         return int(a.fmi2GetInteger(c, &r.bonds, 1, v));
       }},
      {"fmi2GetBoolean", [&a](void* c, const Refs& r) {
         fmi2Boolean v[1];
         return int(a.fmi2GetBoolean(c, &r.unknown, 1, v));
       }},
      {"fmi2GetString", [&a](void* c, const Refs& r) {
         fmi2String v[1];
         return int(a.fmi2GetString(c, &r.scenario, 1, v));
       }},
      {"fmi2SetReal", [&a](void* c, const Refs& r) {
         const fmi2Real v[] = {700.0};
         return int(a.fmi2SetReal(c, &r.T, 1, v));
       }},
      {"fmi2SetInteger", [&a](void* c, const Refs& r) {
         const fmi2Integer v[] = {1};
         return int(a.fmi2SetInteger(c, &r.bonds, 1, v));  // an output: never settable
       }},
      {"fmi2SetBoolean", [&a](void* c, const Refs& r) {
         const fmi2Boolean v[] = {fmi2True};
         return int(a.fmi2SetBoolean(c, &r.unknown, 1, v));
       }},
      {"fmi2SetString", [&a](void* c, const Refs& r) {
         const fmi2String v[] = {kSmallScenario.c_str()};
         return int(a.fmi2SetString(c, &r.scenario, 1, v));
       }},
      {"fmi2GetFMUstate", [&a](void* c, const Refs&) {
         fmi2FMUstate s = nullptr;
         const int st = a.fmi2GetFMUstate(c, &s);
         if (s) a.fmi2FreeFMUstate(c, &s);
         return st;
       }},
      {"fmi2SetFMUstate", [&a](void* c, const Refs&) { return int(a.fmi2SetFMUstate(c, nullptr)); }},
      {"fmi2FreeFMUstate", [&a](void* c, const Refs&) {
         fmi2FMUstate s = nullptr;  // a null state: nothing to free, OK by the standard
         return int(a.fmi2FreeFMUstate(c, &s));
       }},
      {"fmi2SerializedFMUstateSize", [&a](void* c, const Refs&) {
         size_t n = 0;
         return int(a.fmi2SerializedFMUstateSize(c, nullptr, &n));
       }},
      {"fmi2SerializeFMUstate", [&a](void* c, const Refs&) {
         fmi2Byte b[16];
         return int(a.fmi2SerializeFMUstate(c, nullptr, b, sizeof b));
       }},
      {"fmi2DeSerializeFMUstate", [&a](void* c, const Refs&) {
         const fmi2Byte b[16] = {};
         fmi2FMUstate s = nullptr;
         const int st = a.fmi2DeSerializeFMUstate(c, b, sizeof b, &s);
         if (s) a.fmi2FreeFMUstate(c, &s);
         return st;
       }},
      {"fmi2GetDirectionalDerivative", [&a](void* c, const Refs& r) {
         const fmi2Real dv[] = {1.0};
         fmi2Real out[1];
         return int(a.fmi2GetDirectionalDerivative(c, &r.sigma, 1, &r.T, 1, dv, out));
       }},
      {"fmi2EnterEventMode", [&a](void* c, const Refs&) { return int(a.fmi2EnterEventMode(c)); }},
      {"fmi2NewDiscreteStates", [&a](void* c, const Refs&) {
         fmi2EventInfo e{};
         return int(a.fmi2NewDiscreteStates(c, &e));
       }},
      {"fmi2EnterContinuousTimeMode", [&a](void* c, const Refs&) { return int(a.fmi2EnterContinuousTimeMode(c)); }},
      {"fmi2CompletedIntegratorStep", [&a](void* c, const Refs&) {
         fmi2Boolean x = fmi2False, y = fmi2False;
         return int(a.fmi2CompletedIntegratorStep(c, fmi2True, &x, &y));
       }},
      {"fmi2SetTime", [&a](void* c, const Refs&) { return int(a.fmi2SetTime(c, 1.0)); }},
      {"fmi2SetContinuousStates", [&a](void* c, const Refs&) {
         const fmi2Real x[] = {0.0};
         return int(a.fmi2SetContinuousStates(c, x, 1));
       }},
      {"fmi2GetDerivatives", [&a](void* c, const Refs&) {
         fmi2Real x[1];
         return int(a.fmi2GetDerivatives(c, x, 1));
       }},
      {"fmi2GetEventIndicators", [&a](void* c, const Refs&) {
         fmi2Real x[1];
         return int(a.fmi2GetEventIndicators(c, x, 1));
       }},
      {"fmi2GetContinuousStates", [&a](void* c, const Refs&) {
         fmi2Real x[1];
         return int(a.fmi2GetContinuousStates(c, x, 1));
       }},
      {"fmi2GetNominalsOfContinuousStates", [&a](void* c, const Refs&) {
         fmi2Real x[1];
         return int(a.fmi2GetNominalsOfContinuousStates(c, x, 1));
       }},
      {"fmi2SetRealInputDerivatives", [&a](void* c, const Refs& r) {
         const fmi2Integer order[] = {1};
         const fmi2Real v[] = {0.0};
         return int(a.fmi2SetRealInputDerivatives(c, &r.T, 1, order, v));
       }},
      {"fmi2GetRealOutputDerivatives", [&a](void* c, const Refs& r) {
         const fmi2Integer order[] = {1};
         fmi2Real v[1];
         return int(a.fmi2GetRealOutputDerivatives(c, &r.sigma, 1, order, v));
       }},
      {"fmi2DoStep", [&a](void* c, const Refs&) { return int(a.fmi2DoStep(c, 0.0, 1.0, fmi2True)); }},
      {"fmi2CancelStep", [&a](void* c, const Refs&) { return int(a.fmi2CancelStep(c)); }},
      {"fmi2GetStatus", [&a](void* c, const Refs&) {
         fmi2Status s = fmi2OK;
         return int(a.fmi2GetStatus(c, fmi2DoStepStatus, &s));
       }},
      {"fmi2GetRealStatus", [&a](void* c, const Refs&) {
         fmi2Real v = 0;
         return int(a.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &v));
       }},
      {"fmi2GetIntegerStatus", [&a](void* c, const Refs&) {
         fmi2Integer v = 0;
         return int(a.fmi2GetIntegerStatus(c, fmi2LastSuccessfulTime, &v));
       }},
      {"fmi2GetBooleanStatus", [&a](void* c, const Refs&) {
         fmi2Boolean v = fmi2False;
         return int(a.fmi2GetBooleanStatus(c, fmi2Terminated, &v));
       }},
      {"fmi2GetStringStatus", [&a](void* c, const Refs&) {
         fmi2String v = nullptr;
         return int(a.fmi2GetStringStatus(c, fmi2PendingStatus, &v));
       }},
  };
}

// FMI 3's Get/Set of a type this FMU has no variables of, through one macro-free helper.
template <class T, class G, class S>
void no_type_pair(Table& t, const std::string& name, G get, S set) {
  t.emplace_back("fmi3Get" + name, [get](void* c, const Refs& r) {
    T v[1]{};
    return int(get(c, &r.unknown, 1, v, 1));
  });
  t.emplace_back("fmi3Set" + name, [set](void* c, const Refs& r) {
    const T v[1]{};
    return int(set(c, &r.unknown, 1, v, 1));
  });
}

Table fmi3_table(const fmi_master::Fmi3Api& a) {
  Table t = {
      {"fmi3GetVersion", [&a](void*, const Refs&) { return a.fmi3GetVersion() ? -1 : kError; }},
      {"fmi3SetDebugLogging", [&a](void* c, const Refs&) {
         const fmi3String cats[] = {"logStatusError"};
         return int(a.fmi3SetDebugLogging(c, fmi3True, 1, cats));
       }},
      {"fmi3InstantiateModelExchange", [&a](void*, const Refs&) {
         return a.fmi3InstantiateModelExchange("x", "token", "", fmi3False, fmi3False, nullptr, nullptr) ? kFatal : -1;
       }},
      {"fmi3InstantiateCoSimulation", [&a](void*, const Refs&) {  // a wrong token and no logger
         return a.fmi3InstantiateCoSimulation("x", "token", "", fmi3False, fmi3False, fmi3False, fmi3False, nullptr, 0,
                                              nullptr, nullptr, nullptr)
                    ? kFatal
                    : -1;
       }},
      {"fmi3InstantiateScheduledExecution", [&a](void*, const Refs&) {
         return a.fmi3InstantiateScheduledExecution("x", "token", "", fmi3False, fmi3False, nullptr, nullptr, nullptr,
                                                    nullptr, nullptr)
                    ? kFatal
                    : -1;
       }},
      {"fmi3FreeInstance", [](void*, const Refs&) { return -1; }},  // called by every test's end
      {"fmi3EnterInitializationMode", [&a](void* c, const Refs&) {
         return int(a.fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 430));
       }},
      {"fmi3ExitInitializationMode", [&a](void* c, const Refs&) { return int(a.fmi3ExitInitializationMode(c)); }},
      {"fmi3EnterEventMode", [&a](void* c, const Refs&) { return int(a.fmi3EnterEventMode(c)); }},
      {"fmi3Terminate", [&a](void* c, const Refs&) { return int(a.fmi3Terminate(c)); }},
      {"fmi3Reset", [&a](void* c, const Refs&) { return int(a.fmi3Reset(c)); }},
      {"fmi3GetFloat64", [&a](void* c, const Refs& r) {
         fmi3Float64 v[1];
         return int(a.fmi3GetFloat64(c, &r.sigma, 1, v, 1));
       }},
      {"fmi3GetInt32", [&a](void* c, const Refs& r) {
         fmi3Int32 v[1];
         return int(a.fmi3GetInt32(c, &r.bonds, 1, v, 1));
       }},
      {"fmi3GetString", [&a](void* c, const Refs& r) {
         fmi3String v[1];
         return int(a.fmi3GetString(c, &r.scenario, 1, v, 1));
       }},
      {"fmi3SetFloat64", [&a](void* c, const Refs& r) {
         const fmi3Float64 v[] = {700.0};
         return int(a.fmi3SetFloat64(c, &r.T, 1, v, 1));
       }},
      {"fmi3SetInt32", [&a](void* c, const Refs& r) {
         const fmi3Int32 v[] = {1};
         return int(a.fmi3SetInt32(c, &r.bonds, 1, v, 1));
       }},
      {"fmi3SetString", [&a](void* c, const Refs& r) {
         const fmi3String v[] = {kSmallScenario.c_str()};
         return int(a.fmi3SetString(c, &r.scenario, 1, v, 1));
       }},
      {"fmi3GetBinary", [&a](void* c, const Refs& r) {
         size_t n[1];
         fmi3Binary v[1];
         return int(a.fmi3GetBinary(c, &r.unknown, 1, n, v, 1));
       }},
      {"fmi3SetBinary", [&a](void* c, const Refs& r) {
         const size_t n[] = {1};
         const fmi3Byte byte = 0;
         const fmi3Binary v[] = {&byte};
         return int(a.fmi3SetBinary(c, &r.unknown, 1, n, v, 1));
       }},
      {"fmi3GetClock", [&a](void* c, const Refs& r) {
         fmi3Clock v[1];
         return int(a.fmi3GetClock(c, &r.unknown, 1, v));
       }},
      {"fmi3SetClock", [&a](void* c, const Refs& r) {
         const fmi3Clock v[] = {fmi3ClockActive};
         return int(a.fmi3SetClock(c, &r.unknown, 1, v));
       }},
      {"fmi3GetNumberOfVariableDependencies", [&a](void* c, const Refs& r) {
         size_t n = 0;
         return int(a.fmi3GetNumberOfVariableDependencies(c, r.sigma, &n));
       }},
      {"fmi3GetVariableDependencies", [&a](void* c, const Refs& r) {
         size_t e[1], k[1];
         fmi3ValueReference v[1];
         fmi3DependencyKind d[1];
         return int(a.fmi3GetVariableDependencies(c, r.sigma, e, v, k, d, 1));
       }},
      {"fmi3GetFMUState", [&a](void* c, const Refs&) {
         fmi3FMUState s = nullptr;
         const int st = a.fmi3GetFMUState(c, &s);
         if (s) a.fmi3FreeFMUState(c, &s);
         return st;
       }},
      {"fmi3SetFMUState", [&a](void* c, const Refs&) { return int(a.fmi3SetFMUState(c, nullptr)); }},
      {"fmi3FreeFMUState", [&a](void* c, const Refs&) {
         fmi3FMUState s = nullptr;
         return int(a.fmi3FreeFMUState(c, &s));
       }},
      {"fmi3SerializedFMUStateSize", [&a](void* c, const Refs&) {
         size_t n = 0;
         return int(a.fmi3SerializedFMUStateSize(c, nullptr, &n));
       }},
      {"fmi3SerializeFMUState", [&a](void* c, const Refs&) {
         fmi3Byte b[16];
         return int(a.fmi3SerializeFMUState(c, nullptr, b, sizeof b));
       }},
      {"fmi3DeserializeFMUState", [&a](void* c, const Refs&) {
         const fmi3Byte b[16] = {};
         fmi3FMUState s = nullptr;
         const int st = a.fmi3DeserializeFMUState(c, b, sizeof b, &s);
         if (s) a.fmi3FreeFMUState(c, &s);
         return st;
       }},
      {"fmi3GetDirectionalDerivative", [&a](void* c, const Refs& r) {
         const fmi3Float64 seed[] = {1.0};
         fmi3Float64 out[1];
         return int(a.fmi3GetDirectionalDerivative(c, &r.sigma, 1, &r.T, 1, seed, 1, out, 1));
       }},
      {"fmi3GetAdjointDerivative", [&a](void* c, const Refs& r) {
         const fmi3Float64 seed[] = {1.0};
         fmi3Float64 out[1];
         return int(a.fmi3GetAdjointDerivative(c, &r.sigma, 1, &r.T, 1, seed, 1, out, 1));
       }},
      {"fmi3EnterConfigurationMode", [&a](void* c, const Refs&) { return int(a.fmi3EnterConfigurationMode(c)); }},
      {"fmi3ExitConfigurationMode", [&a](void* c, const Refs&) { return int(a.fmi3ExitConfigurationMode(c)); }},
      {"fmi3GetIntervalDecimal", [&a](void* c, const Refs& r) {
         fmi3Float64 v[1];
         fmi3IntervalQualifier q[1];
         return int(a.fmi3GetIntervalDecimal(c, &r.unknown, 1, v, q));
       }},
      {"fmi3GetIntervalFraction", [&a](void* c, const Refs& r) {
         fmi3UInt64 x[1], y[1];
         fmi3IntervalQualifier q[1];
         return int(a.fmi3GetIntervalFraction(c, &r.unknown, 1, x, y, q));
       }},
      {"fmi3GetShiftDecimal", [&a](void* c, const Refs& r) {
         fmi3Float64 v[1];
         return int(a.fmi3GetShiftDecimal(c, &r.unknown, 1, v));
       }},
      {"fmi3GetShiftFraction", [&a](void* c, const Refs& r) {
         fmi3UInt64 x[1], y[1];
         return int(a.fmi3GetShiftFraction(c, &r.unknown, 1, x, y));
       }},
      {"fmi3SetIntervalDecimal", [&a](void* c, const Refs& r) {
         const fmi3Float64 v[] = {1.0};
         return int(a.fmi3SetIntervalDecimal(c, &r.unknown, 1, v));
       }},
      {"fmi3SetIntervalFraction", [&a](void* c, const Refs& r) {
         const fmi3UInt64 x[] = {1}, y[] = {1};
         return int(a.fmi3SetIntervalFraction(c, &r.unknown, 1, x, y));
       }},
      {"fmi3SetShiftDecimal", [&a](void* c, const Refs& r) {
         const fmi3Float64 v[] = {1.0};
         return int(a.fmi3SetShiftDecimal(c, &r.unknown, 1, v));
       }},
      {"fmi3SetShiftFraction", [&a](void* c, const Refs& r) {
         const fmi3UInt64 x[] = {1}, y[] = {1};
         return int(a.fmi3SetShiftFraction(c, &r.unknown, 1, x, y));
       }},
      {"fmi3EvaluateDiscreteStates", [&a](void* c, const Refs&) { return int(a.fmi3EvaluateDiscreteStates(c)); }},
      {"fmi3UpdateDiscreteStates", [&a](void* c, const Refs&) {
         fmi3Boolean b1, b2, b3, b4, b5;
         fmi3Float64 next = 0;
         return int(a.fmi3UpdateDiscreteStates(c, &b1, &b2, &b3, &b4, &b5, &next));
       }},
      {"fmi3EnterContinuousTimeMode", [&a](void* c, const Refs&) { return int(a.fmi3EnterContinuousTimeMode(c)); }},
      {"fmi3CompletedIntegratorStep", [&a](void* c, const Refs&) {
         fmi3Boolean x = fmi3False, y = fmi3False;
         return int(a.fmi3CompletedIntegratorStep(c, fmi3True, &x, &y));
       }},
      {"fmi3SetTime", [&a](void* c, const Refs&) { return int(a.fmi3SetTime(c, 1.0)); }},
      {"fmi3SetContinuousStates", [&a](void* c, const Refs&) {
         const fmi3Float64 x[] = {0.0};
         return int(a.fmi3SetContinuousStates(c, x, 1));
       }},
      {"fmi3GetContinuousStateDerivatives", [&a](void* c, const Refs&) {
         fmi3Float64 x[1];
         return int(a.fmi3GetContinuousStateDerivatives(c, x, 1));
       }},
      {"fmi3GetEventIndicators", [&a](void* c, const Refs&) {
         fmi3Float64 x[1];
         return int(a.fmi3GetEventIndicators(c, x, 1));
       }},
      {"fmi3GetContinuousStates", [&a](void* c, const Refs&) {
         fmi3Float64 x[1];
         return int(a.fmi3GetContinuousStates(c, x, 1));
       }},
      {"fmi3GetNominalsOfContinuousStates", [&a](void* c, const Refs&) {
         fmi3Float64 x[1];
         return int(a.fmi3GetNominalsOfContinuousStates(c, x, 1));
       }},
      {"fmi3GetNumberOfEventIndicators", [&a](void* c, const Refs&) {
         size_t n = 0;
         return int(a.fmi3GetNumberOfEventIndicators(c, &n));
       }},
      {"fmi3GetNumberOfContinuousStates", [&a](void* c, const Refs&) {
         size_t n = 0;
         return int(a.fmi3GetNumberOfContinuousStates(c, &n));
       }},
      {"fmi3EnterStepMode", [&a](void* c, const Refs&) { return int(a.fmi3EnterStepMode(c)); }},
      {"fmi3GetOutputDerivatives", [&a](void* c, const Refs& r) {
         const fmi3Int32 order[] = {1};
         fmi3Float64 v[1];
         return int(a.fmi3GetOutputDerivatives(c, &r.sigma, 1, order, v, 1));
       }},
      {"fmi3DoStep", [&a](void* c, const Refs&) {
         fmi3Boolean e, term, early;
         fmi3Float64 last = 0;
         return int(a.fmi3DoStep(c, 0.0, 1.0, fmi3True, &e, &term, &early, &last));
       }},
      {"fmi3ActivateModelPartition", [&a](void* c, const Refs& r) {
         return int(a.fmi3ActivateModelPartition(c, r.unknown, 0.0));
       }},
  };
  no_type_pair<fmi3Float32>(t, "Float32", a.fmi3GetFloat32, a.fmi3SetFloat32);
  no_type_pair<fmi3Int8>(t, "Int8", a.fmi3GetInt8, a.fmi3SetInt8);
  no_type_pair<fmi3UInt8>(t, "UInt8", a.fmi3GetUInt8, a.fmi3SetUInt8);
  no_type_pair<fmi3Int16>(t, "Int16", a.fmi3GetInt16, a.fmi3SetInt16);
  no_type_pair<fmi3UInt16>(t, "UInt16", a.fmi3GetUInt16, a.fmi3SetUInt16);
  no_type_pair<fmi3UInt32>(t, "UInt32", a.fmi3GetUInt32, a.fmi3SetUInt32);
  no_type_pair<fmi3Int64>(t, "Int64", a.fmi3GetInt64, a.fmi3SetInt64);
  no_type_pair<fmi3UInt64>(t, "UInt64", a.fmi3GetUInt64, a.fmi3SetUInt64);
  no_type_pair<fmi3Boolean>(t, "Boolean", a.fmi3GetBoolean, a.fmi3SetBoolean);
  return t;
}

// The names of the version's function list (the header's X macro), to check a table is whole.
std::set<std::string> fmi2_names() {
  std::set<std::string> s;
#define FMI_TEST_NAME(ret, name, params) s.insert(#name);
  FMI2_FUNCTION_LIST(FMI_TEST_NAME)
  return s;
}
std::set<std::string> fmi3_names() {
  std::set<std::string> s;
  FMI3_FUNCTION_LIST(FMI_TEST_NAME)
#undef FMI_TEST_NAME
  return s;
}

// Whether the instance's log grew by an Error (or worse) record since `before` records.
bool logged_error_since(const Instance& in, std::size_t before) {
  for (std::size_t k = before; k < in.log().size(); ++k)
    if (in.log()[k].status >= kError && !in.log()[k].message.empty()) return true;
  return false;
}

void every_function(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs refs(*fmu);
  const Table table = version == 2 ? fmi2_table(fmu->fmi2()) : fmi3_table(fmu->fmi3());
  std::set<std::string> named;
  for (const auto& [name, call] : table) named.insert(name);
  CHECK(named == (version == 2 ? fmi2_names() : fmi3_names()));  // every exported function is called

  // A call that may change the instance's state gets a fresh instance brought to the phase;
  // the others (queries, and the refusals of what the FMU does not support) share one per phase.
  const auto may_change_state = [](const std::string& name) {
    for (const char* prefix : {"Set", "Enter", "Exit", "Terminate", "Reset", "DoStep", "DeSerialize", "Deserialize",
                               "Update", "Evaluate", "Activate", "Completed", "NewDiscrete", "Cancel"})
      if (name.compare(4, std::strlen(prefix), prefix) == 0) return true;
    return false;
  };
  std::size_t ok = 0, refused = 0;
  for (const Phase phase : kPhases) {
    auto shared = at(*fmu, phase);
    for (const auto& [name, call] : table) {
      INFO("FMI " << version << ", " << name << " in " << phase_name(phase));
      std::unique_ptr<Instance> fresh = may_change_state(name) ? at(*fmu, phase) : nullptr;
      Instance& in = fresh ? *fresh : *shared;
      const std::size_t before = in.log().size();
      const int status = call(in.handle(), refs);
      CHECK(status != kFatal);
      if (status >= kError) {
        CHECK(logged_error_since(in, before));  // an error always says why
        ++refused;
      } else if (status >= 0) {
        ++ok;
      }
      // The instance still answers; terminate and free work (free: the Instance's destructor).
      double x = 0;
      const int got = in.get_real(refs.sigma, x);
      CHECK((got == kOK || got == kError));
      if (fresh) {
        const int term = fresh->terminate();
        CHECK((term == kOK || term == kError));
      }
    }
    const int term = shared->terminate();
    CHECK((term == kOK || term == kError));
  }
  INFO(ok << " calls answered OK or Warning, " << refused << " refused with a logged reason");
  CHECK(ok > 0);
  CHECK(refused > 0);
}

// Every instance function with a null, a freed and a foreign (the master's own) instance pointer:
// fmiError (the reason on stderr: there is no instance whose logger could be called), no crash.
void unknown_instances(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs refs(*fmu);
  const Table table = version == 2 ? fmi2_table(fmu->fmi2()) : fmi3_table(fmu->fmi3());
  void* freed = nullptr;
  {
    auto in = instantiate(*fmu, "freed");
    freed = in->handle();
  }  // freed here (fmiFreeInstance)
  double foreign_object[64] = {};
  void* const pointers[] = {nullptr, freed, foreign_object};
  const std::set<std::string> no_instance = {"fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate",
                                             "fmi2FreeInstance", "fmi3GetVersion", "fmi3InstantiateModelExchange",
                                             "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution",
                                             "fmi3FreeInstance"};
  for (void* p : pointers) {
    for (const auto& [name, call] : table) {
      if (no_instance.count(name)) continue;
      INFO("FMI " << version << ", " << name << " with instance pointer " << p);
      CHECK(call(p, refs) == kError);
    }
    // Freeing an unknown pointer is refused, not a double free.
    if (version == 2)
      fmu->fmi2().fmi2FreeInstance(p);
    else
      fmu->fmi3().fmi3FreeInstance(p);
  }
  // A live instance still works after all that.
  auto in = at(*fmu, Phase::stepping);
  CHECK(in->set_real(refs.T, 720.0) == kOK);
  CHECK(in->do_step(0.0, 1.0) == kOK);
}

// Value references and buffers: unknown references, the wrong type, null arrays, wrong sizes.
void bad_arguments(const fs::path& file, int version) {
  auto fmu = Fmu::open(file);
  const Refs r(*fmu);
  auto in = at(*fmu, Phase::stepping);
  void* c = in->handle();
  double d[2] = {};
  std::int32_t i[2] = {};
  const char* s[2] = {};
  struct Case {
    const char* what;
    std::function<int()> call;
  };
  std::vector<Case> cases;
  if (version == 2) {
    const auto& a = fmu->fmi2();
    cases = {
        {"GetReal of an unknown reference", [&] { return int(a.fmi2GetReal(c, &r.unknown, 1, d)); }},
        {"GetReal of an Integer variable", [&] { return int(a.fmi2GetReal(c, &r.bonds, 1, d)); }},
        {"GetInteger of a Real variable", [&] { return int(a.fmi2GetInteger(c, &r.sigma, 1, i)); }},
        {"GetString of a Real variable", [&] { return int(a.fmi2GetString(c, &r.sigma, 1, s)); }},
        {"GetReal with null references", [&] { return int(a.fmi2GetReal(c, nullptr, 1, d)); }},
        {"GetReal into a null array", [&] { return int(a.fmi2GetReal(c, &r.sigma, 1, nullptr)); }},
        {"SetReal from a null array", [&] { return int(a.fmi2SetReal(c, &r.T, 1, nullptr)); }},
        {"SetReal of an output", [&] { return int(a.fmi2SetReal(c, &r.sigma, 1, d)); }},
        {"SetString of a null string", [&] { return int(a.fmi2SetString(c, &r.scenario, 1, s)); }},
        {"SetDebugLogging with a null category", [&] { return int(a.fmi2SetDebugLogging(c, fmi2True, 1, nullptr)); }},
        {"GetFMUstate into a null pointer", [&] { return int(a.fmi2GetFMUstate(c, nullptr)); }},
        {"SerializedFMUstateSize into a null size", [&] {
           fmi2FMUstate st = nullptr;
           REQUIRE(a.fmi2GetFMUstate(c, &st) == fmi2OK);
           const int out = a.fmi2SerializedFMUstateSize(c, st, nullptr);
           a.fmi2FreeFMUstate(c, &st);
           return out;
         }},
        {"SerializeFMUstate into a buffer one byte short", [&] {
           fmi2FMUstate st = nullptr;
           REQUIRE(a.fmi2GetFMUstate(c, &st) == fmi2OK);
           size_t n = 0;
           REQUIRE(a.fmi2SerializedFMUstateSize(c, st, &n) == fmi2OK);
           std::vector<fmi2Byte> b(n - 1);
           const int out = a.fmi2SerializeFMUstate(c, st, b.data(), b.size());
           a.fmi2FreeFMUstate(c, &st);
           return out;
         }},
        {"DeSerializeFMUstate of null bytes", [&] {
           fmi2FMUstate st = nullptr;
           return int(a.fmi2DeSerializeFMUstate(c, nullptr, 64, &st));
         }},
        {"DoStep with a negative step", [&] { return int(a.fmi2DoStep(c, 0.0, -1.0, fmi2True)); }},
        {"DoStep at the wrong time", [&] { return int(a.fmi2DoStep(c, 5.0, 1.0, fmi2True)); }},
        {"GetRealStatus into a null pointer", [&] { return int(a.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, nullptr)); }},
    };
  } else {
    const auto& a = fmu->fmi3();
    cases = {
        {"GetFloat64 of an unknown reference", [&] { return int(a.fmi3GetFloat64(c, &r.unknown, 1, d, 1)); }},
        {"GetFloat64 of an Int32 variable", [&] { return int(a.fmi3GetFloat64(c, &r.bonds, 1, d, 1)); }},
        {"GetInt32 of a Float64 variable", [&] { return int(a.fmi3GetInt32(c, &r.sigma, 1, i, 1)); }},
        {"GetFloat64 with nValues != nValueReferences", [&] { return int(a.fmi3GetFloat64(c, &r.sigma, 1, d, 2)); }},
        {"SetFloat64 with nValues != nValueReferences", [&] { return int(a.fmi3SetFloat64(c, &r.T, 1, d, 0)); }},
        {"GetFloat64 with null references", [&] { return int(a.fmi3GetFloat64(c, nullptr, 1, d, 1)); }},
        {"GetFloat64 into a null array", [&] { return int(a.fmi3GetFloat64(c, &r.sigma, 1, nullptr, 1)); }},
        {"SetString of a null string", [&] { return int(a.fmi3SetString(c, &r.scenario, 1, s, 1)); }},
        {"GetFMUState into a null pointer", [&] { return int(a.fmi3GetFMUState(c, nullptr)); }},
        {"SerializeFMUState into a buffer one byte short", [&] {
           fmi3FMUState st = nullptr;
           REQUIRE(a.fmi3GetFMUState(c, &st) == fmi3OK);
           size_t n = 0;
           REQUIRE(a.fmi3SerializedFMUStateSize(c, st, &n) == fmi3OK);
           std::vector<fmi3Byte> b(n - 1);
           const int out = a.fmi3SerializeFMUState(c, st, b.data(), b.size());
           a.fmi3FreeFMUState(c, &st);
           return out;
         }},
        {"DeserializeFMUState of null bytes", [&] {
           fmi3FMUState st = nullptr;
           return int(a.fmi3DeserializeFMUState(c, nullptr, 64, &st));
         }},
        {"DoStep with a negative step", [&] {
           fmi3Boolean e, t, early;
           fmi3Float64 last;
           return int(a.fmi3DoStep(c, 0.0, -1.0, fmi3True, &e, &t, &early, &last));
         }},
        {"DoStep at the wrong time", [&] {
           fmi3Boolean e, t, early;
           fmi3Float64 last;
           return int(a.fmi3DoStep(c, 5.0, 1.0, fmi3True, &e, &t, &early, &last));
         }},
    };
  }
  for (const Case& k : cases) {
    INFO("FMI " << version << ": " << k.what);
    const std::size_t before = in->log().size();
    CHECK(k.call() == kError);
    CHECK(logged_error_since(*in, before));
  }
  // After every refusal the instance steps on as if nothing happened.
  CHECK(in->set_real(r.T, 720.0) == kOK);
  CHECK(in->do_step(0.0, 1.0) == kOK);
  CHECK(in->terminate() == kOK);
}

}  // namespace

TEST_CASE("FMI 2: every exported function in every state answers a status, errors with a logged reason", "[fmi][slow]") {
  every_function(kFmu2, 2);
}
TEST_CASE("FMI 3: every exported function in every state answers a status, errors with a logged reason", "[fmi][slow]") {
  every_function(kFmu3, 3);
}
TEST_CASE("FMI 2: a null, freed or foreign instance pointer is refused by every function", "[fmi]") {
  unknown_instances(kFmu2, 2);
}
TEST_CASE("FMI 3: a null, freed or foreign instance pointer is refused by every function", "[fmi]") {
  unknown_instances(kFmu3, 3);
}
TEST_CASE("FMI 2: unknown references, wrong types, null arrays and short buffers are refused with a reason", "[fmi]") {
  bad_arguments(kFmu2, 2);
}
TEST_CASE("FMI 3: unknown references, wrong types, null arrays and short buffers are refused with a reason", "[fmi]") {
  bad_arguments(kFmu3, 3);
}
