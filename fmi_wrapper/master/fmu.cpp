#include "master/fmu.hpp"

#include <dlfcn.h>

#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace fmi_master {
namespace fs = std::filesystem;

const char* status_name(Status s) {
  static const char* names[] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
  return s >= 0 && s <= 5 ? names[s] : "?";
}

std::unique_ptr<Fmu> Fmu::open(const fs::path& fmu_file) {
  std::unique_ptr<Fmu> f(new Fmu);
  f->unpacked_ = std::make_unique<UnpackedFmu>(fmu_file);
  f->load(f->unpacked_->dir());
  return f;
}

std::unique_ptr<Fmu> Fmu::open_folder(const fs::path& dir) {
  std::unique_ptr<Fmu> f(new Fmu);
  f->load(fs::absolute(dir));
  return f;
}

void Fmu::load(const fs::path& dir) {
  dir_ = dir;
  md_ = read_model_description(dir / "modelDescription.xml");
  if (!md_.co_simulation) throw MasterInputError(dir.string() + ": the FMU offers no Co-Simulation interface");
  binary_ = dir / "binaries" / (md_.fmi_version == 2 ? "linux64" : "x86_64-linux") / (md_.model_identifier + ".so");
  if (!fs::is_regular_file(binary_)) throw MasterInputError(dir.string() + ": no binary " + binary_.string() + " for this platform in the FMU");
  handle_ = dlopen(binary_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) throw MasterError("dlopen " + binary_.string() + ": " + dlerror());
#define FMI_MASTER_LOAD(table, ret, name, params)                                \
  table.name = reinterpret_cast<name##TYPE*>(dlsym(handle_, #name));             \
  if (!table.name) missing_.push_back(#name);
  if (md_.fmi_version == 2) {
#define FMI_MASTER_LOAD2(ret, name, params) FMI_MASTER_LOAD(fmi2_, ret, name, params)
    FMI2_FUNCTION_LIST(FMI_MASTER_LOAD2)
#undef FMI_MASTER_LOAD2
    if (!fmi2_.fmi2Instantiate || !fmi2_.fmi2DoStep || !fmi2_.fmi2FreeInstance)
      throw MasterError(binary_.string() + ": not an FMI 2 Co-Simulation binary (no fmi2Instantiate/fmi2DoStep)");
  } else {
#define FMI_MASTER_LOAD3(ret, name, params) FMI_MASTER_LOAD(fmi3_, ret, name, params)
    FMI3_FUNCTION_LIST(FMI_MASTER_LOAD3)
#undef FMI_MASTER_LOAD3
    if (!fmi3_.fmi3InstantiateCoSimulation || !fmi3_.fmi3DoStep || !fmi3_.fmi3FreeInstance)
      throw MasterError(binary_.string() + ": not an FMI 3 Co-Simulation binary (no fmi3InstantiateCoSimulation)");
  }
#undef FMI_MASTER_LOAD
}

Fmu::~Fmu() {
  if (handle_) dlclose(handle_);
}

namespace {
std::string file_uri(const fs::path& p) {
  std::string out = "file://";
  for (unsigned char c : p.string()) {
    if (std::isalnum(c) || std::strchr("/-._~", c)) out += static_cast<char>(c);
    else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      out += b;
    }
  }
  return out;
}
}  // namespace

std::unique_ptr<Instance> Fmu::instantiate(const std::string& name, bool logging_on,
                                           std::function<void(const LogRecord&)> echo) {
  std::unique_ptr<Instance> in(new Instance(*this, std::move(echo)));
  const fs::path resources = dir_ / "resources";
  if (version() == 2) {
    in->callbacks_.logger = &Instance::fmi2_logger;
    in->callbacks_.allocateMemory = std::calloc;
    in->callbacks_.freeMemory = std::free;
    in->callbacks_.stepFinished = nullptr;
    in->callbacks_.componentEnvironment = in.get();
    const std::string uri = file_uri(resources);
    in->handle_ = fmi2_.fmi2Instantiate(name.c_str(), fmi2CoSimulation, md_.token.c_str(), uri.c_str(),
                                        &in->callbacks_, fmi2False, logging_on ? fmi2True : fmi2False);
  } else {
    const std::string path = resources.string() + "/";
    in->handle_ = fmi3_.fmi3InstantiateCoSimulation(name.c_str(), md_.token.c_str(), path.c_str(), fmi3False,
                                                    logging_on, fmi3False, fmi3False, nullptr, 0, in.get(),
                                                    &Instance::fmi3_logger, nullptr);
  }
  if (!in->handle_) throw MasterError("cannot instantiate " + md_.model_name + ": " + in->last_error());
  return in;
}

// ---- Instance ----

void Instance::add_log(Status s, const char* category, const std::string& message) {
  log_.push_back({s, category ? category : "", message});
  if (echo_) echo_(log_.back());
}

void Instance::fmi2_logger(fmi2ComponentEnvironment env, fmi2String, fmi2Status status, fmi2String category,
                           fmi2String message, ...) {
  char buf[4096];
  va_list args;
  va_start(args, message);
  std::vsnprintf(buf, sizeof buf, message ? message : "", args);
  va_end(args);
  if (env) static_cast<Instance*>(env)->add_log(static_cast<Status>(status), category, buf);
}

void Instance::fmi3_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
  if (env) static_cast<Instance*>(env)->add_log(static_cast<Status>(status), category, message ? message : "");
}

std::string Instance::last_error() const {
  for (auto it = log_.rbegin(); it != log_.rend(); ++it)
    if (it->status >= kError) return it->message;
  return log_.empty() ? "(no message)" : log_.back().message;
}

Instance::~Instance() {
  if (!handle_) return;
  if (fmu_.version() == 2) fmu_.fmi2().fmi2FreeInstance(handle_);
  else fmu_.fmi3().fmi3FreeInstance(handle_);
}

Status Instance::enter_initialization(double start, std::optional<double> stop) {
  if (fmu_.version() == 2) {
    const Status s = fmu_.fmi2().fmi2SetupExperiment(handle_, fmi2False, 0, start, stop ? fmi2True : fmi2False,
                                                      stop.value_or(0));
    if (s >= kError) return s;
    return fmu_.fmi2().fmi2EnterInitializationMode(handle_);
  }
  return fmu_.fmi3().fmi3EnterInitializationMode(handle_, fmi3False, 0, start, stop.has_value(), stop.value_or(0));
}

Status Instance::exit_initialization() {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2ExitInitializationMode(handle_)
                             : fmu_.fmi3().fmi3ExitInitializationMode(handle_);
}

Status Instance::do_step(double t, double h) {
  if (fmu_.version() == 2) return fmu_.fmi2().fmi2DoStep(handle_, t, h, fmi2False);
  fmi3Boolean event = false, terminate = false, early = false;
  fmi3Float64 last = 0;
  return fmu_.fmi3().fmi3DoStep(handle_, t, h, fmi3False, &event, &terminate, &early, &last);
}

Status Instance::terminate() {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2Terminate(handle_) : fmu_.fmi3().fmi3Terminate(handle_);
}
Status Instance::reset() { return fmu_.version() == 2 ? fmu_.fmi2().fmi2Reset(handle_) : fmu_.fmi3().fmi3Reset(handle_); }

Status Instance::set_real(std::uint32_t vr, double x) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2SetReal(handle_, &vr, 1, &x)
                             : fmu_.fmi3().fmi3SetFloat64(handle_, &vr, 1, &x, 1);
}
Status Instance::set_integer(std::uint32_t vr, std::int32_t x) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2SetInteger(handle_, &vr, 1, &x)
                             : fmu_.fmi3().fmi3SetInt32(handle_, &vr, 1, &x, 1);
}
Status Instance::set_boolean(std::uint32_t vr, bool x) {
  if (fmu_.version() == 2) {
    const fmi2Boolean b = x ? fmi2True : fmi2False;
    return fmu_.fmi2().fmi2SetBoolean(handle_, &vr, 1, &b);
  }
  return fmu_.fmi3().fmi3SetBoolean(handle_, &vr, 1, &x, 1);
}
Status Instance::set_string(std::uint32_t vr, const std::string& x) {
  const char* p = x.c_str();
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2SetString(handle_, &vr, 1, &p)
                             : fmu_.fmi3().fmi3SetString(handle_, &vr, 1, &p, 1);
}
Status Instance::get_real(std::uint32_t vr, double& x) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2GetReal(handle_, &vr, 1, &x)
                             : fmu_.fmi3().fmi3GetFloat64(handle_, &vr, 1, &x, 1);
}
Status Instance::get_integer(std::uint32_t vr, std::int32_t& x) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2GetInteger(handle_, &vr, 1, &x)
                             : fmu_.fmi3().fmi3GetInt32(handle_, &vr, 1, &x, 1);
}
Status Instance::get_boolean(std::uint32_t vr, bool& x) {
  if (fmu_.version() == 2) {
    fmi2Boolean b = fmi2False;
    const Status s = fmu_.fmi2().fmi2GetBoolean(handle_, &vr, 1, &b);
    x = b != fmi2False;
    return s;
  }
  return fmu_.fmi3().fmi3GetBoolean(handle_, &vr, 1, &x, 1);
}
Status Instance::get_string(std::uint32_t vr, std::string& x) {
  const char* p = nullptr;
  const Status s = fmu_.version() == 2 ? fmu_.fmi2().fmi2GetString(handle_, &vr, 1, &p)
                                       : fmu_.fmi3().fmi3GetString(handle_, &vr, 1, &p, 1);
  x = p ? p : "";
  return s;
}

Status Instance::set_from_text(const ModelVariable& v, const std::string& text) {
  try {
    std::size_t used = 0;
    switch (v.type) {
      case VarType::real: {
        const double x = std::stod(text, &used);
        if (used != text.size()) break;
        return set_real(v.vr, x);
      }
      case VarType::integer: {
        const long x = std::stol(text, &used);
        if (used != text.size()) break;
        return set_integer(v.vr, static_cast<std::int32_t>(x));
      }
      case VarType::boolean:
        if (text == "true" || text == "1") return set_boolean(v.vr, true);
        if (text == "false" || text == "0") return set_boolean(v.vr, false);
        break;
      case VarType::string: return set_string(v.vr, text);
      case VarType::other: throw MasterError("variable '" + v.name + "' is of type " + v.type_name + ", which the master does not set");
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  }
  throw MasterError("'" + text + "' is not a valid " + v.type_name + " value for '" + v.name + "'");
}

Status Instance::get_as_text(const ModelVariable& v, std::string& text) {
  Status s = kError;
  char buf[64];
  switch (v.type) {
    case VarType::real: {
      double x = 0;
      s = get_real(v.vr, x);
      std::snprintf(buf, sizeof buf, "%.17g", x);
      text = buf;
      break;
    }
    case VarType::integer: {
      std::int32_t x = 0;
      s = get_integer(v.vr, x);
      text = std::to_string(x);
      break;
    }
    case VarType::boolean: {
      bool x = false;
      s = get_boolean(v.vr, x);
      text = x ? "1" : "0";
      break;
    }
    case VarType::string: s = get_string(v.vr, text); break;
    case VarType::other: text.clear(); return kOK;
  }
  return s;
}

Status Instance::get_state(void** state) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2GetFMUstate(handle_, state) : fmu_.fmi3().fmi3GetFMUState(handle_, state);
}
Status Instance::set_state(void* state) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2SetFMUstate(handle_, state) : fmu_.fmi3().fmi3SetFMUState(handle_, state);
}
Status Instance::free_state(void** state) {
  return fmu_.version() == 2 ? fmu_.fmi2().fmi2FreeFMUstate(handle_, state)
                             : fmu_.fmi3().fmi3FreeFMUState(handle_, state);
}
Status Instance::serialize_state(void* state, std::vector<std::uint8_t>& bytes) {
  std::size_t n = 0;
  Status s = fmu_.version() == 2 ? fmu_.fmi2().fmi2SerializedFMUstateSize(handle_, state, &n)
                                 : fmu_.fmi3().fmi3SerializedFMUStateSize(handle_, state, &n);
  if (s >= kError) return s;
  bytes.assign(n, 0);
  return fmu_.version() == 2
             ? fmu_.fmi2().fmi2SerializeFMUstate(handle_, state, reinterpret_cast<fmi2Byte*>(bytes.data()), n)
             : fmu_.fmi3().fmi3SerializeFMUState(handle_, state, bytes.data(), n);
}
Status Instance::deserialize_state(const std::vector<std::uint8_t>& bytes, void** state) {
  return fmu_.version() == 2
             ? fmu_.fmi2().fmi2DeSerializeFMUstate(handle_, reinterpret_cast<const fmi2Byte*>(bytes.data()),
                                                   bytes.size(), state)
             : fmu_.fmi3().fmi3DeserializeFMUState(handle_, bytes.data(), bytes.size(), state);
}

}  // namespace fmi_master
