// One FMU instance, independent of the FMI version: the lifecycle state machine, the
// parameters and inputs of the variable table, the Stepper it owns, logging, and the FMU
// state (in memory and serialized). The fmi2*/fmi3* functions are thin layers over it.
// No globals: every instance owns everything it uses.
#pragma once

#include "checkpoints/checkpoint.hpp"
#include "fmu/variables.hpp"
#include "stepper/stepper.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::fmu {

enum class Status { ok, warning, discard, error, fatal };

// Lifecycle (FMI 2 Co-Simulation names in brackets): instantiated, initialization mode,
// step mode [stepComplete], terminated, error (after a failed step: terminate, reset, free).
enum class Mode : std::uint8_t { instantiated = 0, initialization = 1, step = 2, terminated = 3, error = 4 };
const char* mode_name(Mode m);

struct Parameters {
  std::string scenario = "scenario.yaml";
  std::string boundary = "free";
  std::int32_t seed = 0;
  double max_dT_per_iteration_K = 0.05;
  double relax_kinetic_ratio = 1e-3;
  std::int32_t relax_max_iterations = 2000;
  std::int32_t threads = 1;
};

struct Inputs {
  double T_K = 723.15;
  double eps[3] = {0, 0, 0};
};

// Everything an FMU state holds: lifecycle, parameters, inputs, experiment times, and (once
// the sample is built) the full checkpoint: engine, stepper (master time, inputs, the history's
// digest: a state's size does not grow with the number of steps), scenario.
struct Snapshot {
  Mode mode = Mode::instantiated;
  Parameters parameters;
  Inputs inputs;
  double start_time_s = 0;
  bool stop_defined = false;
  double stop_time_s = 0;
  std::optional<dem::Checkpoint> checkpoint;
};

// Serialized FMU state: magic tag, format version, the snapshot's own fields, the checkpoint
// as serialize_checkpoint() encodes it, and a checksum of everything before it.
inline constexpr std::uint32_t kStateFormatVersion = 1;
std::vector<std::byte> serialize_snapshot(const Snapshot& s);
// Throws std::runtime_error naming what is wrong for foreign, truncated or damaged bytes.
Snapshot deserialize_snapshot(const std::byte* data, std::size_t size);

// An FMU state handle (fmi2FMUstate / fmi3FMUState points at one).
struct StateHandle {
  static constexpr std::uint64_t kMagic = 0x54444d4653544154ull;  // "TDMFSTAT"
  std::uint64_t magic = kMagic;
  Snapshot snapshot;
  std::optional<std::vector<std::byte>> bytes;  // cached serialization
};

class Instance {
 public:
  // status, category, message
  using Logger = std::function<void(Status, const std::string&, const std::string&)>;

  // `resources`: the folder of the FMU's resources (empty when the master gave none).
  Instance(std::string name, std::filesystem::path resources, Logger logger, bool logging_on);

  const std::string& name() const { return name_; }
  Mode mode() const { return mode_; }

  Status set_debug_logging(bool on, std::size_t n, const char* const categories[]);

  // FMI 2: fmi2SetupExperiment (instantiated only).
  Status setup_experiment(double start_s, bool stop_defined, double stop_s);
  // instantiated -> initialization (FMI 3 passes the experiment times here).
  Status enter_initialization(const char* fn);
  Status enter_initialization(const char* fn, double start_s, bool stop_defined, double stop_s);
  // initialization -> step: builds the sample and the stepper from the parameters.
  Status exit_initialization(const char* fn);
  Status do_step(const char* fn, double t_s, double h_s);
  Status terminate(const char* fn);
  Status reset(const char* fn);

  Status get_real(const char* fn, const std::uint32_t vr[], std::size_t n, double out[]);
  Status get_integer(const char* fn, const std::uint32_t vr[], std::size_t n, std::int32_t out[]);
  // The strings stay valid until the next call on this instance.
  Status get_string(const char* fn, const std::uint32_t vr[], std::size_t n, const char* out[]);
  Status set_real(const char* fn, const std::uint32_t vr[], std::size_t n, const double in[]);
  Status set_integer(const char* fn, const std::uint32_t vr[], std::size_t n, const std::int32_t in[]);
  Status set_string(const char* fn, const std::uint32_t vr[], std::size_t n, const char* const in[]);

  // FMU states.
  Status get_state(const char* fn, void** state);
  Status set_state(const char* fn, void* state);
  Status free_state(const char* fn, void** state);
  Status serialized_size(const char* fn, void* state, std::size_t* size);
  Status serialize(const char* fn, void* state, std::byte* out, std::size_t size);
  Status deserialize(const char* fn, const std::byte* in, std::size_t size, void** state);

  // An error for a function the FMU does not support (Model Exchange, Scheduled Execution,
  // derivatives, clocks, other FMI 3 types), with the reason logged.
  Status unsupported(const char* fn, const std::string& why);
  // Logs an error (category logStatusError) and returns Status::error.
  Status error(const char* fn, const std::string& message);
  void log(Status status, const std::string& category, const std::string& message);

  // The current time of the master (start time + advanced master time).
  double time() const;

 private:
  bool require_mode(const char* fn, std::initializer_list<Mode> allowed);
  Status check_set(const char* fn, const Variable& v);
  // The variable of value reference vr if it exists and is of `type`; otherwise logs why and
  // returns nullptr.
  const Variable* typed_variable(const char* fn, std::uint32_t vr, Type type);
  void build();  // the scenario's sample, engine and stepper (throws on failure)
  void refresh_outputs();
  std::optional<double> real_value(std::uint32_t vr) const;
  std::optional<std::int32_t> integer_value(std::uint32_t vr) const;
  Snapshot snapshot() const;
  void restore(const Snapshot& s);
  StateHandle* handle_of(const char* fn, void* state);

  std::string name_;
  std::filesystem::path resources_;
  Logger logger_;
  bool logging_on_ = false;
  std::vector<std::string> enabled_categories_;  // empty: all

  Mode mode_ = Mode::instantiated;
  Parameters parameters_;
  Inputs inputs_;
  double start_time_s_ = 0;
  bool stop_defined_ = false;
  double stop_time_s_ = 0;
  bool experiment_set_ = false;

  std::string scenario_text_, scenario_name_;
  std::unique_ptr<dem::Stepper> stepper_;
  bool stale_ = true;  // a parameter changed since the stepper was built
  dem::StepperOutputs outputs_;
  std::vector<std::string> string_buffer_;
};

}  // namespace thermodem::fmu
