// The FMI 3.0 functions over fmu::Instance. Co-Simulation (without event mode) is supported;
// Model Exchange, Scheduled Execution, clocks, derivatives and the variable types the FMU does
// not declare are exported and answer fmi3Error with a reason.
#define FMI3_FUNCTION_EXPORT __attribute__((visibility("default")))
#include "fmi3/fmi3Functions.h"

#include "fmu/entry_points.hpp"
#include "fmu/instance.hpp"

#include <exception>
#include <memory>
#include <string>
#include <utility>

using thermodem::fmu::Instance;
using thermodem::fmu::Status;

namespace {

struct Fmi3Instance {
  fmi3InstanceEnvironment environment = nullptr;
  fmi3LogMessageCallback log = nullptr;
  std::unique_ptr<Instance> core;
};

fmi3Status to_fmi3(Status s) {
  switch (s) {
    case Status::ok: return fmi3OK;
    case Status::warning: return fmi3Warning;
    case Status::discard: return fmi3Discard;
    case Status::error: return fmi3Error;
    case Status::fatal: return fmi3Fatal;
  }
  return fmi3Error;
}

using Entry = thermodem::fmu::EntryPoints<Fmi3Instance>;

// Runs `body` on the instance behind c (Entry::call: an unknown instance or an escaped exception
// is fmi3Error).
template <class F>
fmi3Status guarded(fmi3Instance c, const char* fn, F&& body) {
  return to_fmi3(Entry::call(c, fn, std::forward<F>(body)));
}

fmi3Status unsupported(fmi3Instance c, const char* fn, const std::string& why) {
  return guarded(c, fn, [&](Instance& in) { return in.unsupported(fn, why); });
}

// Get/Set of a type the FMU has no variables of: every value reference is unknown.
fmi3Status no_such_type(fmi3Instance c, const char* fn, const fmi3ValueReference vr[], size_t n, const char* type) {
  return guarded(c, fn, [&](Instance& in) {
    if (n == 0) return Status::ok;
    return in.error(fn, "unknown value reference " + std::to_string(vr ? vr[0] : 0) + " (this FMU has no " + type +
                            " variables)");
  });
}

constexpr const char* kNoME = "Model Exchange is not supported: this FMU is Co-Simulation only";
constexpr const char* kNoEvents = "event mode is not supported (hasEventMode=false)";
constexpr const char* kNoClocks = "this FMU has no clocks";

void say(fmi3LogMessageCallback log, fmi3InstanceEnvironment env, const std::string& msg) {
  if (log) log(env, fmi3Error, "logStatusError", msg.c_str());
}

bool check_count(Instance& in, const char* fn, size_t nvr, size_t nValues) {
  if (nvr == nValues) return true;
  in.error(fn, "nValues " + std::to_string(nValues) + " != nValueReferences " + std::to_string(nvr) +
                   " (all variables are scalars)");
  return false;
}

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
  return guarded(c, __func__,
                 [&](Instance& in) { return in.set_debug_logging(loggingOn, nCategories, categories); });
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                          fmi3InstanceEnvironment env, fmi3LogMessageCallback log) {
  say(log, env, std::string("fmi3InstantiateModelExchange: ") + kNoME);
  return nullptr;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                               fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                               fmi3ClockUpdateCallback, fmi3LockPreemptionCallback,
                                               fmi3UnlockPreemptionCallback) {
  say(log, env, "fmi3InstantiateScheduledExecution: Scheduled Execution is not supported: this FMU is Co-Simulation only");
  return nullptr;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean /*visible*/, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean /*earlyReturnAllowed*/,
                                         const fmi3ValueReference[], size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
                                         fmi3IntermediateUpdateCallback) {
  try {
    const std::string name = instanceName ? instanceName : "";
    if (name.empty()) {
      say(log, env, "fmi3InstantiateCoSimulation: instanceName must not be empty");
      return nullptr;
    }
    const std::string token = thermodem::fmu::instantiation_token();
    if (!instantiationToken || token != instantiationToken) {
      say(log, env, "fmi3InstantiateCoSimulation: instantiationToken '" +
                        std::string(instantiationToken ? instantiationToken : "(null)") + "' is not this FMU's " +
                        token + " (modelDescription.xml and binary from different builds?)");
      return nullptr;
    }
    if (eventModeUsed) {
      say(log, env, std::string("fmi3InstantiateCoSimulation: eventModeUsed = true, but ") + kNoEvents);
      return nullptr;
    }
    if (nRequiredIntermediateVariables > 0) {
      say(log, env, "fmi3InstantiateCoSimulation: intermediate variable access is not supported");
      return nullptr;
    }
    auto inst = std::make_unique<Fmi3Instance>();
    inst->environment = env;
    inst->log = log;
    Fmi3Instance* raw = inst.get();
    inst->core = std::make_unique<Instance>(
        name, resourcePath && *resourcePath ? std::filesystem::path(resourcePath) : std::filesystem::path(),
        [raw](Status s, const std::string& category, const std::string& message) {
          if (raw->log) raw->log(raw->environment, to_fmi3(s), category.c_str(), message.c_str());
        },
        loggingOn);
    Entry::Live::add(inst.get());
    return inst.release();
  } catch (const std::exception& e) {
    say(log, env, std::string("fmi3InstantiateCoSimulation: ") + e.what());
    return nullptr;
  }
}

void fmi3FreeInstance(fmi3Instance c) { Entry::free(c, __func__); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean, fmi3Float64, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return in.enter_initialization(fn, startTime, stopTimeDefined, stopTime);
  });
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance c) {
  return guarded(c, __func__,
                 [&](Instance& in, const char* fn) { return in.exit_initialization(fn); });
}
fmi3Status fmi3EnterEventMode(fmi3Instance c) { return unsupported(c, __func__, kNoEvents); }
fmi3Status fmi3Terminate(fmi3Instance c) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.terminate(fn); });
}
fmi3Status fmi3Reset(fmi3Instance c) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.reset(fn); });
}

fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.get_real(fn, vr, nvr, values);
  });
}
fmi3Status fmi3GetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[], size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.get_integer(fn, vr, nvr, values);
  });
}
fmi3Status fmi3GetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3String values[],
                         size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.get_string(fn, vr, nvr, values);
  });
}
fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.set_real(fn, vr, nvr, values);
  });
}
fmi3Status fmi3SetInt32(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.set_integer(fn, vr, nvr, values);
  });
}
fmi3Status fmi3SetString(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3String values[],
                         size_t nValues) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (!check_count(in, fn, nvr, nValues)) return Status::error;
    return in.set_string(fn, vr, nvr, values);
  });
}

#define THERMODEM_NO_TYPE(T, NAME)                                                                          \
  fmi3Status fmi3Get##NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, T[], size_t) {        \
    return no_such_type(c, "fmi3Get" #NAME, vr, nvr, #NAME);                                                \
  }                                                                                                         \
  fmi3Status fmi3Set##NAME(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const T[], size_t) {  \
    return no_such_type(c, "fmi3Set" #NAME, vr, nvr, #NAME);                                                \
  }
THERMODEM_NO_TYPE(fmi3Float32, Float32)
THERMODEM_NO_TYPE(fmi3Int8, Int8)
THERMODEM_NO_TYPE(fmi3UInt8, UInt8)
THERMODEM_NO_TYPE(fmi3Int16, Int16)
THERMODEM_NO_TYPE(fmi3UInt16, UInt16)
THERMODEM_NO_TYPE(fmi3UInt32, UInt32)
THERMODEM_NO_TYPE(fmi3Int64, Int64)
THERMODEM_NO_TYPE(fmi3UInt64, UInt64)
THERMODEM_NO_TYPE(fmi3Boolean, Boolean)
#undef THERMODEM_NO_TYPE

fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t[], fmi3Binary[], size_t) {
  return no_such_type(c, __func__, vr, nvr, "Binary");
}
fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t[], const fmi3Binary[],
                         size_t) {
  return no_such_type(c, __func__, vr, nvr, "Binary");
}
fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Clock[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Clock[]) {
  return unsupported(c, __func__, kNoClocks);
}

fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t*) {
  return unsupported(c, __func__, "variable dependencies are not provided");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference, size_t[], fmi3ValueReference[], size_t[],
                                       fmi3DependencyKind[], size_t) {
  return unsupported(c, __func__, "variable dependencies are not provided");
}

fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.get_state(fn, s); });
}
fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.set_state(fn, s); });
}
fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.free_state(fn, s); });
}
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t* size) {
  return guarded(c, __func__,
                 [&](Instance& in, const char* fn) { return in.serialized_size(fn, s, size); });
}
fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte out[], size_t size) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return in.serialize(fn, s, reinterpret_cast<std::byte*>(out), size);
  });
}
fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte bytes[], size_t size, fmi3FMUState* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return in.deserialize(fn, reinterpret_cast<const std::byte*>(bytes), size, s);
  });
}

fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3ValueReference[],
                                        size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) {
  return unsupported(c, __func__, "directional derivatives are not provided");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3ValueReference[],
                                    size_t, const fmi3Float64[], size_t, fmi3Float64[], size_t) {
  return unsupported(c, __func__, "adjoint derivatives are not provided");
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) {
  return unsupported(c, __func__, "this FMU has no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) {
  return unsupported(c, __func__, "this FMU has no structural parameters");
}
fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Float64[],
                                  fmi3IntervalQualifier[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3UInt64[], fmi3UInt64[],
                                   fmi3IntervalQualifier[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3Float64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t, fmi3UInt64[], fmi3UInt64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Float64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3UInt64[],
                                   const fmi3UInt64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Float64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3UInt64[],
                                const fmi3UInt64[]) {
  return unsupported(c, __func__, kNoClocks);
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { return unsupported(c, __func__, kNoEvents); }
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*, fmi3Boolean*,
                                    fmi3Boolean*, fmi3Float64*) {
  return unsupported(c, __func__, kNoEvents);
}

fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { return unsupported(c, __func__, kNoME); }
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean, fmi3Boolean*, fmi3Boolean*) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64) { return unsupported(c, __func__, kNoME); }
fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t*) {
  return unsupported(c, __func__, kNoME);
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t*) {
  return unsupported(c, __func__, kNoME);
}

fmi3Status fmi3EnterStepMode(fmi3Instance c) { return unsupported(c, __func__, kNoEvents); }
fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference[], size_t, const fmi3Int32[],
                                    fmi3Float64[], size_t) {
  return unsupported(c, __func__, "output derivatives are not provided (maxOutputDerivativeOrder=0)");
}
fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 t, fmi3Float64 h, fmi3Boolean, fmi3Boolean* eventHandlingNeeded,
                      fmi3Boolean* terminateSimulation, fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    const Status s = in.do_step(fn, t, h);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = in.time();
    return s;
  });
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference, fmi3Float64) {
  return unsupported(c, __func__, "Scheduled Execution is not supported");
}

}  // extern "C"
