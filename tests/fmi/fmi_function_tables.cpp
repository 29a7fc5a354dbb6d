#include "fmi/fmi_function_tables.hpp"

namespace fmi_test {

using fmi_master::kError;
using fmi_master::kFatal;
using fmi_master::kOK;

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::instantiated: return "instantiated";
    case Phase::initialization: return "initialization mode";
    case Phase::stepping: return "step mode";
    case Phase::terminated: return "terminated";
  }
  return "?";
}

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

namespace {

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

}  // namespace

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

bool logged_error_since(const Instance& in, std::size_t before) {
  for (std::size_t k = before; k < in.log().size(); ++k)
    if (in.log()[k].status >= kError && !in.log()[k].message.empty()) return true;
  return false;
}

}  // namespace fmi_test
