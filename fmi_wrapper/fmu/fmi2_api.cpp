// The FMI 2.0 functions over fmu::Instance. Co-Simulation is supported; the Model Exchange
// functions and the derivative functions are exported and answer fmi2Error with a reason.
#define FMI2_FUNCTION_EXPORT __attribute__((visibility("default")))
#include "fmi2/fmi2Functions.h"

#include "fmu/entry_points.hpp"
#include "fmu/instance.hpp"
#include "fmu/resources.hpp"

#include <exception>
#include <string>
#include <utility>

using thermodem::fmu::Instance;
using thermodem::fmu::Status;

namespace {

struct Fmi2Instance {
  explicit Fmi2Instance(const fmi2CallbackFunctions& cb) : callbacks(cb) {}
  fmi2CallbackFunctions callbacks;
  std::string name;
  std::unique_ptr<Instance> core;
};

fmi2Status to_fmi2(Status s) {
  switch (s) {
    case Status::ok: return fmi2OK;
    case Status::warning: return fmi2Warning;
    case Status::discard: return fmi2Discard;
    case Status::error: return fmi2Error;
    case Status::fatal: return fmi2Fatal;
  }
  return fmi2Error;
}

using Entry = thermodem::fmu::EntryPoints<Fmi2Instance>;

// Runs `body` on the instance behind c (Entry::call: an unknown instance or an escaped exception
// is fmi2Error).
template <class F>
fmi2Status guarded(fmi2Component c, const char* fn, F&& body) {
  return to_fmi2(Entry::call(c, fn, std::forward<F>(body)));
}

fmi2Status unsupported(fmi2Component c, const char* fn, const char* why) {
  return guarded(c, fn, [&](Instance& in) { return in.unsupported(fn, why); });
}

constexpr const char* kNoME = "Model Exchange is not supported: this FMU is Co-Simulation only";

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  return guarded(c, __func__,
                 [&](Instance& in) { return in.set_debug_logging(loggingOn != fmi2False, nCategories, categories); });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean /*visible*/, fmi2Boolean loggingOn) {
  if (!functions || !functions->logger) return nullptr;  // the standard requires a logger
  const std::string name = instanceName ? instanceName : "";
  auto say = [&](fmi2Status st, const char* cat, const std::string& msg) {
    functions->logger(functions->componentEnvironment, name.c_str(), st, cat, "%s", msg.c_str());
  };
  try {
    if (name.empty()) {
      say(fmi2Error, "logStatusError", "fmi2Instantiate: instanceName must not be empty");
      return nullptr;
    }
    if (fmuType != fmi2CoSimulation) {
      say(fmi2Error, "logStatusError", std::string("fmi2Instantiate: ") + kNoME);
      return nullptr;
    }
    const std::string token = thermodem::fmu::instantiation_token();
    if (!fmuGUID || token != fmuGUID) {
      say(fmi2Error, "logStatusError",
          "fmi2Instantiate: GUID '" + std::string(fmuGUID ? fmuGUID : "(null)") + "' is not this FMU's " + token +
              " (modelDescription.xml and binary from different builds?)");
      return nullptr;
    }
    std::filesystem::path resources;
    if (fmuResourceLocation && *fmuResourceLocation) {
      try {
        resources = thermodem::fmu::path_of_file_uri(fmuResourceLocation);
      } catch (const std::exception& e) {
        say(fmi2Error, "logStatusError", std::string("fmi2Instantiate: fmuResourceLocation: ") + e.what());
        return nullptr;
      }
    }
    auto inst = std::make_unique<Fmi2Instance>(*functions);
    inst->name = name;
    Fmi2Instance* raw = inst.get();
    inst->core = std::make_unique<Instance>(
        name, resources,
        [raw](Status s, const std::string& category, const std::string& message) {
          raw->callbacks.logger(raw->callbacks.componentEnvironment, raw->name.c_str(), to_fmi2(s),
                                category.c_str(), "%s", message.c_str());
        },
        loggingOn != fmi2False);
    Entry::Live::add(inst.get());
    return inst.release();
  } catch (const std::exception& e) {
    say(fmi2Error, "logStatusError", std::string("fmi2Instantiate: ") + e.what());
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component c) { Entry::free(c, __func__); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean /*toleranceDefined*/, fmi2Real /*tolerance*/,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  return guarded(c, __func__,
                 [&](Instance& in) { return in.setup_experiment(startTime, stopTimeDefined != fmi2False, stopTime); });
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, __func__,
                 [&](Instance& in, const char* fn) { return in.enter_initialization(fn); });
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, __func__,
                 [&](Instance& in, const char* fn) { return in.exit_initialization(fn); });
}
fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.terminate(fn); });
}
fmi2Status fmi2Reset(fmi2Component c) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.reset(fn); });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.get_real(fn, vr, nvr, value); });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.get_integer(fn, vr, nvr, value); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return nvr == 0 ? Status::ok : in.error(fn, "unknown value reference " + std::to_string(vr ? vr[0] : 0) + " (this FMU has no Boolean variables)");
  });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.get_string(fn, vr, nvr, value); });
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.set_real(fn, vr, nvr, value); });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.set_integer(fn, vr, nvr, value); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return nvr == 0 ? Status::ok : in.error(fn, "unknown value reference " + std::to_string(vr ? vr[0] : 0) + " (this FMU has no Boolean variables)");
  });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.set_string(fn, vr, nvr, value); });
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.get_state(fn, s); });
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.set_state(fn, s); });
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.free_state(fn, s); });
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* size) {
  return guarded(c, __func__,
                 [&](Instance& in, const char* fn) { return in.serialized_size(fn, s, size); });
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte out[], size_t size) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return in.serialize(fn, s, reinterpret_cast<std::byte*>(out), size);
  });
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte in_bytes[], size_t size, fmi2FMUstate* s) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    return in.deserialize(fn, reinterpret_cast<const std::byte*>(in_bytes), size, s);
  });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  return unsupported(c, __func__, "directional derivatives are not provided (providesDirectionalDerivative=false)");
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { return unsupported(c, __func__, kNoME); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo*) { return unsupported(c, __func__, kNoME); }
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return unsupported(c, __func__, kNoME); }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean*, fmi2Boolean*) {
  return unsupported(c, __func__, kNoME);
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real) { return unsupported(c, __func__, kNoME); }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real[], size_t) { return unsupported(c, __func__, kNoME); }
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real[], size_t) {
  return unsupported(c, __func__, kNoME);
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real[], size_t) {
  return unsupported(c, __func__, kNoME);
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return unsupported(c, __func__, "input derivatives are not used (canInterpolateInputs=false)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return unsupported(c, __func__, "output derivatives are not provided (maxOutputDerivativeOrder=0)");
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) { return in.do_step(fn, t, h); });
}
fmi2Status fmi2CancelStep(fmi2Component c) {
  return unsupported(c, __func__, "doStep never returns fmi2Pending, so there is no step to cancel");
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return unsupported(c, __func__, "asynchronous doStep is not supported (fmi2GetStatus has nothing to report)");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (s != fmi2LastSuccessfulTime || !value)
      return in.error(fn, "only fmi2LastSuccessfulTime is available");
    *value = in.time();
    return Status::ok;
  });
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return unsupported(c, __func__, "no integer status is defined");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  return guarded(c, __func__, [&](Instance& in, const char* fn) {
    if (s != fmi2Terminated || !value) return in.error(fn, "only fmi2Terminated is available");
    *value = fmi2False;
    return Status::ok;
  });
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return unsupported(c, __func__, "no string status is defined");
}

}  // extern "C"
