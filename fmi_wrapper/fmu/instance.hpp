// One FMU instance, independent of the FMI version: the lifecycle state machine, the
// parameters and inputs of the variable table, the Stepper it owns, logging, and the FMU
// state (in memory and serialized). The fmi2*/fmi3* functions are thin layers over it.
// No globals: every instance owns everything it uses.
#pragma once

#include "fmu/address_set.hpp"
#include "fmu/snapshot.hpp"
#include "fmu/variables.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/stepper/step_guard.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <cstddef>
#include <deque>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace thermodem::fmu {

enum class Status { ok, warning, discard, error, fatal };

// An FMU state (fmi2FMUstate / fmi3FMUState points at one). Its instance owns it and keeps
// the set of the states it handed out: a state argument is looked up there before it is used.
struct StateHandle {
  Snapshot snapshot;
  std::optional<std::vector<std::byte>> bytes;  // cached serialization

  // Every handle of the process (any instance's, live or freed but remembered) is in one
  // AddressSet, so that a state of another instance is recognised by its address alone.
  StateHandle();
  ~StateHandle();
  StateHandle(const StateHandle&) = delete;
  StateHandle& operator=(const StateHandle&) = delete;
  // Whether `p` is the address of a StateHandle of this process (p is not dereferenced).
  static bool exists(const void* p);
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
  // The experiment's start and stop times, checked (instantiated only; FMI 2's
  // fmi2SetupExperiment, FMI 3's fmi3EnterInitializationMode).
  Status set_experiment(const char* fn, double start_s, bool stop_defined, double stop_s);
  Status check_set(const char* fn, const Variable& v);
  // Empty when x may be face f's own T_inf (h: false) or h, else why not (dem::face_input_error:
  // against the faces in convection once the stepper is built, else the range alone).
  std::string face_input_error(int f, bool h, double x) const;
  // The face inputs against the stepper just built: an error naming the first refused.
  Status check_face_inputs(const char* fn);
  // The stepper setting (stepper/stepper_settings.hpp) a parameter's value reference is, or null.
  static const dem::StepperSettingSpec* stepper_setting(std::uint32_t vr);
  // Sets stepper setting vr to x after its range check (an error naming it otherwise).
  Status set_stepper_setting(const char* fn, std::uint32_t vr, double x);
  // The variable of value reference vr if it exists and is of `type`; otherwise logs why and
  // returns nullptr.
  const Variable* typed_variable(const char* fn, std::uint32_t vr, Type type);
  // The scenario file parameter `scenario` names: a relative one in this instance's resources
  // folder (throws when the master gave none).
  std::filesystem::path scenario_file(const std::string& scenario) const;
  void build();  // the scenario's sample, engine and stepper (throws on failure)
  void refresh_outputs();
  // The guards' thresholds and energy bound for the stepper just built or restored, from the
  // scenario text it was built from.
  void arm_guards();
  // The physics guards after a step (see do_step); throws dem::PhysicsFault for a fatal fault,
  // returns Status::warning (logged) for kinetic energy above its bound and for what the step
  // guard finds (stepper/step_guard.hpp: each quantity once).
  Status check_guards(const char* fn);
  std::optional<double> real_value(std::uint32_t vr) const;
  std::optional<std::int32_t> integer_value(std::uint32_t vr) const;
  Snapshot snapshot() const;
  void restore(const Snapshot& s);
  // The live state `state` is, or nullptr (logged) for null, a foreign pointer, another
  // instance's state or a freed one; `state` is never dereferenced before it is found.
  StateHandle* live_state(const char* fn, const void* state);
  bool was_freed(const void* state) const;
  // Puts a new state into the set; returns the handle for the master.
  void* add_state(std::unique_ptr<StateHandle> h);
  // Takes a live state out of the set and frees it.
  void free_live_state(const void* state);
  static constexpr std::size_t kFreedRemembered = 64;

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

  dem::ScenarioRecord scenario_;              // what the stepper was built from (its checkpoints carry it)
  std::unique_ptr<dem::Stepper> stepper_;
  bool stale_ = true;  // a parameter changed since the stepper was built
  dem::StepperOutputs outputs_;
  dem::GuardSettings guards_;                // the scenario's `guards:`
  std::optional<dem::EnergyGuard> energy_;   // with the largest loads this instance has seen
  std::optional<dem::StepGuard> step_guard_; // quasi-staticity at quiet points, since instantiated or reset
  std::vector<std::string> string_buffer_;
  // The FMU states this instance handed out and has not freed (freed with the instance).
  std::unordered_map<const void*, std::unique_ptr<StateHandle>> states_;
  // The last states it freed, emptied but still allocated, so their addresses cannot belong to
  // anything else: a second free or a use after free is recognised without reading them.
  std::deque<std::unique_ptr<StateHandle>> freed_;
};

}  // namespace thermodem::fmu
