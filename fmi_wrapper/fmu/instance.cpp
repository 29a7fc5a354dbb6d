// fmu::Instance: logging, the lifecycle (setup, initialization, steps with their physics guards,
// terminate, reset) and building the sample and stepper from the parameters. Values:
// instance_values.cpp; FMU states: instance_states.cpp.
#include "fmu/instance.hpp"

#include "thermodem/core/master_time.hpp"
#include "thermodem/core/number_text.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/stepper_factory.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::fmu {
namespace fs = std::filesystem;


Instance::Instance(std::string name, fs::path resources, Logger logger, bool logging_on)
    : name_(std::move(name)), resources_(std::move(resources)), logger_(std::move(logger)), logging_on_(logging_on) {}

void Instance::log(Status status, const std::string& category, const std::string& message) {
  if (!logger_) return;
  const bool always = status == Status::error || status == Status::fatal || status == Status::warning;
  if (!always) {
    if (!logging_on_) return;
    if (!enabled_categories_.empty() &&
        std::find(enabled_categories_.begin(), enabled_categories_.end(), category) == enabled_categories_.end() &&
        std::find(enabled_categories_.begin(), enabled_categories_.end(), "logAll") == enabled_categories_.end())
      return;
  }
  logger_(status, category, message);
}

Status Instance::error(const char* fn, const std::string& message) {
  log(Status::error, "logStatusError", std::string(fn) + ": " + message);
  return Status::error;
}

Status Instance::unsupported(const char* fn, const std::string& why) { return error(fn, why); }

bool Instance::require_mode(const char* fn, std::initializer_list<Mode> allowed) {
  if (std::find(allowed.begin(), allowed.end(), mode_) != allowed.end()) return true;
  std::string list;
  for (Mode m : allowed) list += (list.empty() ? "" : ", ") + std::string(mode_name(m));
  error(fn, std::string("not allowed in state ") + mode_name(mode_) + " (allowed in: " + list + ")");
  return false;
}

double Instance::time() const { return start_time_s_ + (stepper_ ? stepper_->state().master_time_s : 0.0); }

Status Instance::set_debug_logging(bool on, std::size_t n, const char* const categories[]) {
  std::vector<std::string> enabled;
  for (std::size_t k = 0; k < n; ++k) {
    if (!categories || !categories[k]) return error("SetDebugLogging", "null category");
    const auto& known = log_categories();
    if (std::find(known.begin(), known.end(), categories[k]) == known.end())
      return error("SetDebugLogging", std::string("unknown log category '") + categories[k] + "'");
    enabled.emplace_back(categories[k]);
  }
  logging_on_ = on;
  enabled_categories_ = std::move(enabled);
  return Status::ok;
}

Status Instance::set_experiment(const char* fn, double start_s, bool stop_defined, double stop_s) {
  if (!require_mode(fn, {Mode::instantiated})) return Status::error;
  if (!std::isfinite(start_s)) return error(fn, "startTime must be finite, got " + dem::shortest_text(start_s));
  if (stop_defined && !(stop_s >= start_s)) return error(fn, "stopTime " + dem::shortest_text(stop_s) + " before startTime");
  start_time_s_ = start_s;
  stop_defined_ = stop_defined;
  stop_time_s_ = stop_s;
  return Status::ok;
}

Status Instance::setup_experiment(double start_s, bool stop_defined, double stop_s) {
  const Status s = set_experiment("fmi2SetupExperiment", start_s, stop_defined, stop_s);
  if (s == Status::ok) experiment_set_ = true;
  return s;
}

Status Instance::enter_initialization(const char* fn) {
  if (!require_mode(fn, {Mode::instantiated})) return Status::error;
  mode_ = Mode::initialization;
  log(Status::ok, "logEvents", std::string(fn) + ": -> InitializationMode");
  return Status::ok;
}

Status Instance::enter_initialization(const char* fn, double start_s, bool stop_defined, double stop_s) {
  const Status s = set_experiment(fn, start_s, stop_defined, stop_s);
  return s == Status::ok ? enter_initialization(fn) : s;
}

fs::path Instance::scenario_file(const std::string& scenario) const {
  fs::path file = scenario;
  if (file.is_relative()) {
    if (resources_.empty())
      throw std::runtime_error("the master gave no resource location, so the relative scenario '" + scenario +
                               "' cannot be found");
    file = resources_ / file;
  }
  return file;
}

void Instance::build() {
  const fs::path file = scenario_file(parameters_.scenario);
  std::vector<std::string> overrides;
  if (parameters_.seed > 0) overrides.push_back("seed=" + std::to_string(parameters_.seed));
  dem::ScenarioStepper opened =
      dem::stepper_from_scenario(dem::read_scenario(file, overrides), parameters_.stepper, parameters_.threads);
  stepper_ = std::make_unique<dem::Stepper>(std::move(opened.stepper));
  scenario_ = std::move(opened.scenario);
  guards_ = opened.guards;
  arm_guards();
  stale_ = false;
  refresh_outputs();
  log(Status::ok, "logEvents",
      "built '" + file.string() + "': " + std::to_string(outputs_.bonds) + " bonds, " +
          std::to_string(stepper_->engine().elements().size()) + " elements, T = " + dem::shortest_text(outputs_.T_K) + " K");
  // The scenario's own physics warnings, logged as the step guards' are. The call that built
  // returns OK: the state is usable, and masters that stop at any status above OK (fmusim
  // 0.0.39) would not start at all.
  for (const dem::GuardWarning& w : opened.warnings)
    log(Status::warning, "logStatusWarning", "scenario '" + file.string() + "': " + w.message);
}

void Instance::refresh_outputs() { outputs_ = stepper_ ? stepper_->outputs() : dem::StepperOutputs{}; }

Status Instance::exit_initialization(const char* fn) {
  if (!require_mode(fn, {Mode::initialization})) return Status::error;
  try {
    if (stale_ || !stepper_) build();
  } catch (const std::exception& e) {
    stepper_.reset();
    stale_ = true;
    return error(fn, std::string("cannot build the sample: ") + e.what());
  }
  if (check_face_inputs(fn) != Status::ok) return Status::error;  // stays in initialization mode
  mode_ = Mode::step;
  log(Status::ok, "logEvents", std::string(fn) + ": -> StepMode at t = " + dem::shortest_text(time()) + " s");
  return Status::ok;
}

Status Instance::do_step(const char* fn, double t, double h) {
  if (!require_mode(fn, {Mode::step})) return Status::error;
  if (!std::isfinite(h) || h < 0) return error(fn, "communicationStepSize must be finite and >= 0, got " + dem::shortest_text(h));
  if (!std::isfinite(t)) return error(fn, "currentCommunicationPoint must be finite, got " + dem::shortest_text(t));
  const double now = time();
  if (!dem::same_master_time(t, now, h))
    return error(fn, "currentCommunicationPoint " + dem::shortest_text(t) + " s is not the FMU's time " + dem::shortest_text(now) + " s");
  Status status = Status::ok;
  try {
    stepper_->set_temperature(inputs_.T_K);
    stepper_->set_imposed_strain(inputs_.eps);
    stepper_->set_surroundings(inputs_.T_inf_K, inputs_.h_W_per_m2_K);
    for (int f = 0; f < dem::kFaceCount; ++f)
      stepper_->set_face_surroundings(static_cast<dem::Face>(f), inputs_.faces.T_inf_K[f], inputs_.faces.h_W_per_m2_K[f]);
    stepper_->advance(h);
    refresh_outputs();
    status = check_guards(fn);
  } catch (const dem::PhysicsFault& e) {
    mode_ = Mode::error;
    return error(fn, std::string("the step failed the physics guards: ") + e.what() +
                         "; the state is not usable: restore an FMU state taken before the step (SetFMUState), "
                         "reset or free the instance");
  } catch (const std::exception& e) {
    mode_ = Mode::error;
    return error(fn, std::string("the step failed: ") + e.what());
  }
  log(Status::ok, "logAll",
      std::string(fn) + ": t = " + dem::shortest_text(time()) + " s, T = " + dem::shortest_text(outputs_.T_K) + " K, broken " +
          std::to_string(outputs_.broken_bonds));
  return status;
}

// The physics guards of `thermodem run` (libdem/probes/guards.hpp, thresholds: the scenario's
// `guards:`), after every step: a step is the FMU's output interval. They read the state only,
// so a guarded step gives the same bits as an unguarded one.
Status Instance::check_guards(const char* fn) {
  const dem::Engine& engine = stepper_->engine();
  dem::check_state(engine, guards_.escape_fraction);
  energy_->reach(engine);  // the largest loads seen: see arm_guards()
  Status status = Status::ok;
  if (const auto x = energy_->excess(engine, guards_.kinetic_energy_factor)) {
    log(Status::warning, "logStatusWarning",
        std::string(fn) + ": iteration " + std::to_string(engine.iteration()) + ": " + x->message);
    status = Status::warning;
  }
  for (const dem::GuardWarning& w : step_guard_->after_advance(*stepper_)) {
    log(Status::warning, "logStatusWarning", std::string(fn) + ": " + w.message);
    status = Status::warning;
  }
  return status;
}

// The energy bound of the stepper's bonds, keeping the largest loads this instance has seen
// since it was instantiated or reset (a state restored to an earlier, smaller load does not
// lower them).
void Instance::arm_guards() {
  const double dT = energy_ ? energy_->max_temperature_offset_K() : 0.0;
  const double strain = energy_ ? energy_->max_strain() : 0.0;
  energy_.reset();
  if (!stepper_) return;
  energy_.emplace(stepper_->engine(), dT, strain);
  energy_->reach(stepper_->engine());
  if (step_guard_)
    step_guard_->restart(stepper_->engine(), guards_);
  else
    step_guard_.emplace(stepper_->engine(), guards_,
                        [](const dem::StepperSettingSpec& spec) { return "the parameter " + std::string(spec.fmu_name); });
}

Status Instance::terminate(const char* fn) {
  if (!require_mode(fn, {Mode::initialization, Mode::step, Mode::error})) return Status::error;
  mode_ = Mode::terminated;
  log(Status::ok, "logEvents", std::string(fn) + ": -> Terminated");
  return Status::ok;
}

Status Instance::reset(const char* fn) {
  mode_ = Mode::instantiated;
  parameters_ = Parameters{};
  inputs_ = Inputs{};
  start_time_s_ = stop_time_s_ = 0;
  stop_defined_ = experiment_set_ = false;
  stepper_.reset();
  stale_ = true;
  outputs_ = {};
  guards_ = {};
  energy_.reset();
  step_guard_.reset();
  log(Status::ok, "logEvents", std::string(fn) + ": -> Instantiated");
  return Status::ok;
}

}  // namespace thermodem::fmu
