// A Co-Simulation FMU (FMI 2.0 or 3.0) loaded with dlopen, and its instances behind one
// interface. The raw function tables (every FMI function of the version, null when the
// binary lacks it) are public so tests can make calls the interface does not offer.
#pragma once

#include "fmi2/fmi2Functions.h"
#include "fmi3/fmi3Functions.h"
#include "master/fmu_archive.hpp"
#include "master/model_description.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fmi_master {

struct Fmi2Api {
#define FMI_MASTER_POINTER(ret, name, params) name##TYPE* name = nullptr;
  FMI2_FUNCTION_LIST(FMI_MASTER_POINTER)
};
struct Fmi3Api {
  FMI3_FUNCTION_LIST(FMI_MASTER_POINTER)
#undef FMI_MASTER_POINTER
};

// 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal (the same numbers in FMI 2 and 3).
using Status = int;
inline constexpr Status kOK = 0, kWarning = 1, kDiscard = 2, kError = 3, kFatal = 4;
const char* status_name(Status s);

struct LogRecord {
  Status status;
  std::string category, message;
};

class Instance;

class Fmu {
 public:
  // Unpacks the archive into a temporary folder and loads its binary.
  static std::unique_ptr<Fmu> open(const std::filesystem::path& fmu_file);
  // An already unpacked FMU folder (not removed).
  static std::unique_ptr<Fmu> open_folder(const std::filesystem::path& dir);
  ~Fmu();

  const ModelDescription& model() const { return md_; }
  int version() const { return md_.fmi_version; }
  const std::filesystem::path& folder() const { return dir_; }
  const std::filesystem::path& binary() const { return binary_; }
  const Fmi2Api& fmi2() const { return fmi2_; }
  const Fmi3Api& fmi3() const { return fmi3_; }
  // Names of FMI functions of this version the binary does not export.
  const std::vector<std::string>& missing_functions() const { return missing_; }

  // Instantiates for Co-Simulation; throws MasterError (with the FMU's log) on failure.
  // `echo` (may be empty) sees every log message as it arrives.
  std::unique_ptr<Instance> instantiate(const std::string& name, bool logging_on = false,
                                        std::function<void(const LogRecord&)> echo = {});

 private:
  Fmu() = default;
  void load(const std::filesystem::path& dir);

  std::unique_ptr<UnpackedFmu> unpacked_;
  std::filesystem::path dir_, binary_;
  ModelDescription md_;
  void* handle_ = nullptr;
  Fmi2Api fmi2_;
  Fmi3Api fmi3_;
  std::vector<std::string> missing_;
};

class Instance {
 public:
  ~Instance();  // fmi2FreeInstance / fmi3FreeInstance
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  const Fmu& fmu() const { return fmu_; }
  void* handle() const { return handle_; }  // fmi2Component / fmi3Instance
  const std::vector<LogRecord>& log() const { return log_; }
  void clear_log() { log_.clear(); }
  // The newest message of status >= Error, or "" (for error reports).
  std::string last_error() const;

  // FMI 2: SetupExperiment + EnterInitializationMode; FMI 3: EnterInitializationMode.
  Status enter_initialization(double start, std::optional<double> stop = std::nullopt);
  Status exit_initialization();
  Status do_step(double t, double h);
  Status terminate();
  Status reset();

  // By value reference; the type must match the variable's.
  Status set_real(std::uint32_t vr, double x);
  Status set_integer(std::uint32_t vr, std::int32_t x);
  Status set_boolean(std::uint32_t vr, bool x);
  Status set_string(std::uint32_t vr, const std::string& x);
  Status get_real(std::uint32_t vr, double& x);
  Status get_integer(std::uint32_t vr, std::int32_t& x);
  Status get_boolean(std::uint32_t vr, bool& x);
  Status get_string(std::uint32_t vr, std::string& x);
  // A variable by name from its text (parameters from the command line, CSV inputs).
  Status set_from_text(const ModelVariable& v, const std::string& text);
  // The variable's value as text (full precision for reals).
  Status get_as_text(const ModelVariable& v, std::string& text);

  Status get_state(void** state);
  Status set_state(void* state);
  Status free_state(void** state);
  Status serialize_state(void* state, std::vector<std::uint8_t>& bytes);
  Status deserialize_state(const std::vector<std::uint8_t>& bytes, void** state);

 private:
  friend class Fmu;
  Instance(const Fmu& fmu, std::function<void(const LogRecord&)> echo) : fmu_(fmu), echo_(std::move(echo)) {}
  static void fmi2_logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                          fmi2String message, ...);
  static void fmi3_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message);
  void add_log(Status s, const char* category, const std::string& message);

  const Fmu& fmu_;
  void* handle_ = nullptr;
  fmi2CallbackFunctions callbacks_{};
  std::vector<LogRecord> log_;
  std::function<void(const LogRecord&)> echo_;
};

}  // namespace fmi_master
