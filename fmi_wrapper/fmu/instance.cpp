#include "fmu/instance.hpp"

#include "fmu/outputs.hpp"

#include "scenario/scenario.hpp"
#include "setup/scenario_setup.hpp"
#include "stepper/stepper_settings.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace thermodem::fmu {
namespace fs = std::filesystem;

namespace {

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------------------------------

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

Status Instance::setup_experiment(double start_s, bool stop_defined, double stop_s) {
  const char* fn = "fmi2SetupExperiment";
  if (!require_mode(fn, {Mode::instantiated})) return Status::error;
  if (!std::isfinite(start_s)) return error(fn, "startTime must be finite, got " + number(start_s));
  if (stop_defined && !(stop_s >= start_s)) return error(fn, "stopTime " + number(stop_s) + " before startTime");
  start_time_s_ = start_s;
  stop_defined_ = stop_defined;
  stop_time_s_ = stop_s;
  experiment_set_ = true;
  return Status::ok;
}

Status Instance::enter_initialization(const char* fn) {
  if (!require_mode(fn, {Mode::instantiated})) return Status::error;
  mode_ = Mode::initialization;
  log(Status::ok, "logEvents", std::string(fn) + ": -> InitializationMode");
  return Status::ok;
}

Status Instance::enter_initialization(const char* fn, double start_s, bool stop_defined, double stop_s) {
  if (!require_mode(fn, {Mode::instantiated})) return Status::error;
  if (!std::isfinite(start_s)) return error(fn, "startTime must be finite, got " + number(start_s));
  if (stop_defined && !(stop_s >= start_s)) return error(fn, "stopTime " + number(stop_s) + " before startTime");
  start_time_s_ = start_s;
  stop_defined_ = stop_defined;
  stop_time_s_ = stop_s;
  return enter_initialization(fn);
}

void Instance::build() {
  fs::path file = parameters_.scenario;
  if (file.is_relative()) {
    if (resources_.empty())
      throw std::runtime_error("the master gave no resource location, so the relative scenario '" +
                               parameters_.scenario + "' cannot be found");
    file = resources_ / file;
  }
  std::vector<std::string> overrides;
  if (parameters_.seed > 0) overrides.push_back("seed=" + std::to_string(parameters_.seed));
  const dem::Scenario sc = dem::read_scenario(file, overrides);
  dem::SampleStats stats;
  const dem::SampleGeometry g = dem::make_sample(sc, stats);
  dem::Engine engine(g, dem::materials_of(sc), dem::engine_settings(sc, parameters_.threads));
  stepper_ = std::make_unique<dem::Stepper>(std::move(engine), parameters_.stepper);
  scenario_text_ = sc.text;
  scenario_name_ = sc.name;
  scenario_directory_ = file.parent_path();
  guards_ = sc.guards;
  arm_guards();
  stale_ = false;
  refresh_outputs();
  log(Status::ok, "logEvents",
      "built '" + file.string() + "': " + std::to_string(outputs_.bonds) + " bonds, " +
          std::to_string(stepper_->engine().elements().size()) + " elements, T = " + number(outputs_.T_K) + " K");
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
  mode_ = Mode::step;
  log(Status::ok, "logEvents", std::string(fn) + ": -> StepMode at t = " + number(time()) + " s");
  return Status::ok;
}

Status Instance::do_step(const char* fn, double t, double h) {
  if (!require_mode(fn, {Mode::step})) return Status::error;
  if (!std::isfinite(h) || h < 0) return error(fn, "communicationStepSize must be finite and >= 0, got " + number(h));
  if (!std::isfinite(t)) return error(fn, "currentCommunicationPoint must be finite, got " + number(t));
  const double now = time();
  if (std::fabs(t - now) > 1e-9 * std::max({1.0, std::fabs(now), h}))
    return error(fn, "currentCommunicationPoint " + number(t) + " s is not the FMU's time " + number(now) + " s");
  Status status = Status::ok;
  try {
    stepper_->set_temperature(inputs_.T_K);
    stepper_->set_imposed_strain(inputs_.eps);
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
      std::string(fn) + ": t = " + number(time()) + " s, T = " + number(outputs_.T_K) + " K, broken " +
          std::to_string(outputs_.broken_bonds));
  return status;
}

// The physics guards of `thermodem run` (libdem/probes/guards.hpp, thresholds: the scenario's
// `guards:`), after every step: a step is the FMU's output interval. They read the state only,
// so a guarded step gives the same bits as an unguarded one.
Status Instance::check_guards(const char* fn) {
  const dem::Engine& engine = stepper_->engine();
  dem::check_state(engine, guards_.escape_fraction);
  energy_->reach(engine);
  const double factor = guards_.kinetic_energy_factor;
  const double ke = engine.kinetic_energy(), bound = energy_->bound(engine);
  if (!(ke > factor * bound)) return Status::ok;
  log(Status::warning, "logStatusWarning",
      std::string(fn) + ": iteration " + std::to_string(engine.iteration()) + ": kinetic energy " + number(ke) +
          " J exceeds guards.kinetic_energy_factor " + number(factor) +
          " times the most elastic energy the largest loads seen can store (" + number(bound) +
          " J): energy is being created (a time step or a load too large?)");
  return Status::warning;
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
  log(Status::ok, "logEvents", std::string(fn) + ": -> Instantiated");
  return Status::ok;
}

// ---- values ----

std::optional<double> Instance::real_value(std::uint32_t r) const {
  switch (r) {
    case vr::T: return inputs_.T_K;
    case vr::eps_xx_imposed: return inputs_.eps[0];
    case vr::eps_yy_imposed: return inputs_.eps[1];
    case vr::eps_zz_imposed: return inputs_.eps[2];
    default:
      if (const dem::StepperSettingSpec* spec = stepper_setting(r)) return dem::value_of(parameters_.stepper, *spec);
      if (const auto v = output_value(r, outputs_); v && v->type == Type::real) return v->real;
      return std::nullopt;
  }
}

std::optional<std::int32_t> Instance::integer_value(std::uint32_t r) const {
  auto clamp = [](std::uint64_t x) {
    return static_cast<std::int32_t>(std::min<std::uint64_t>(x, std::numeric_limits<std::int32_t>::max()));
  };
  switch (r) {
    case vr::seed: return parameters_.seed;
    case vr::threads: return parameters_.threads;
    default:
      if (const dem::StepperSettingSpec* spec = stepper_setting(r))
        return static_cast<std::int32_t>(dem::value_of(parameters_.stepper, *spec));  // <= int32 max: its range
      if (const auto v = output_value(r, outputs_); v && v->type == Type::integer) return clamp(v->integer);
      return std::nullopt;
  }
}

namespace {
const char* type_name(Type t) { return t == Type::real ? "Real/Float64" : t == Type::integer ? "Integer/Int32" : "String"; }
}  // namespace

const Variable* Instance::typed_variable(const char* fn, std::uint32_t vr, Type type) {
  const Variable* v = find_variable(vr);
  if (!v) {
    error(fn, "unknown value reference " + std::to_string(vr));
    return nullptr;
  }
  if (v->type != type) {
    error(fn, "value reference " + std::to_string(vr) + " (" + v->name + ") is of type " + type_name(v->type) +
                  ", not " + type_name(type));
    return nullptr;
  }
  return v;
}

#define THERMODEM_CHECK_GET(TYPE)                                                                         \
  if (!require_mode(fn, {Mode::initialization, Mode::step, Mode::terminated, Mode::error})) return Status::error; \
  if (n > 0 && (!vrs || !out)) return error(fn, "null value reference or value array");                  \
  for (std::size_t k = 0; k < n; ++k) {                                                                   \
    const Variable* v = typed_variable(fn, vrs[k], TYPE);                                                 \
    if (!v) return Status::error;                                                                         \
    if (v->causality == Causality::output && mode_ == Mode::initialization && (stale_ || !stepper_)) {    \
      try {                                                                                               \
        build();                                                                                          \
      } catch (const std::exception& e) {                                                                 \
        stepper_.reset();                                                                                 \
        stale_ = true;                                                                                    \
        return error(fn, std::string("cannot build the sample for output ") + v->name + ": " + e.what()); \
      }                                                                                                   \
    }                                                                                                     \
  }

Status Instance::get_real(const char* fn, const std::uint32_t vrs[], std::size_t n, double out[]) {
  THERMODEM_CHECK_GET(Type::real)
  for (std::size_t k = 0; k < n; ++k) out[k] = *real_value(vrs[k]);
  return Status::ok;
}

Status Instance::get_integer(const char* fn, const std::uint32_t vrs[], std::size_t n, std::int32_t out[]) {
  THERMODEM_CHECK_GET(Type::integer)
  for (std::size_t k = 0; k < n; ++k) out[k] = *integer_value(vrs[k]);
  return Status::ok;
}

Status Instance::get_string(const char* fn, const std::uint32_t vrs[], std::size_t n, const char* out[]) {
  THERMODEM_CHECK_GET(Type::string)
  string_buffer_.clear();
  string_buffer_.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    string_buffer_.push_back(vrs[k] == vr::scenario   ? parameters_.scenario
                             : vrs[k] == vr::boundary ? dem::boundary_name(parameters_.stepper.boundary)
                                                      : dem::relaxation_name(parameters_.stepper.relaxation));
  for (std::size_t k = 0; k < n; ++k) out[k] = string_buffer_[k].c_str();
  return Status::ok;
}
#undef THERMODEM_CHECK_GET

const dem::StepperSettingSpec* Instance::stepper_setting(std::uint32_t r) {
  const Variable* v = find_variable(r);
  return v && v->causality == Causality::parameter ? dem::find_stepper_setting(v->name) : nullptr;
}

Status Instance::set_stepper_setting(const char* fn, std::uint32_t r, double x) {
  const dem::StepperSettingSpec* spec = stepper_setting(r);
  if (!spec) return error(fn, "value reference " + std::to_string(r) + " cannot be set");
  if (const std::string why = dem::range_error(*spec, x); !why.empty()) return error(fn, std::string(spec->fmu_name) + " " + why);
  dem::assign(parameters_.stepper, *spec, x);
  stale_ = true;
  return Status::ok;
}

Status Instance::check_set(const char* fn, const Variable& v) {
  if (v.causality == Causality::output)
    return error(fn, std::string("'") + v.name + "' is an output and cannot be set");
  if (v.causality == Causality::parameter) {
    if (!require_mode(fn, {Mode::instantiated, Mode::initialization})) return Status::error;
  } else if (!require_mode(fn, {Mode::instantiated, Mode::initialization, Mode::step})) {
    return Status::error;
  }
  return Status::ok;
}

#define THERMODEM_CHECK_SET(TYPE)                                                                       \
  if (n > 0 && (!vrs || !in)) return error(fn, "null value reference or value array");                 \
  for (std::size_t k = 0; k < n; ++k) {                                                                 \
    const Variable* v = typed_variable(fn, vrs[k], TYPE);                                               \
    if (!v) return Status::error;                                                                       \
    if (check_set(fn, *v) != Status::ok) return Status::error;                                          \
  }

Status Instance::set_real(const char* fn, const std::uint32_t vrs[], std::size_t n, const double in[]) {
  THERMODEM_CHECK_SET(Type::real)
  for (std::size_t k = 0; k < n; ++k) {
    const double x = in[k];
    const std::uint32_t r = vrs[k];
    const std::string name = find_variable(r)->name;
    if (!std::isfinite(x)) return error(fn, name + " must be finite, got " + number(x));
    switch (r) {
      case vr::T:
        if (!(x > 0)) return error(fn, "T must be > 0 K, got " + number(x));
        inputs_.T_K = x;
        break;
      case vr::eps_xx_imposed:
      case vr::eps_yy_imposed:
      case vr::eps_zz_imposed:
        if (!(std::fabs(x) < 0.1)) return error(fn, name + " must be below 0.1 in magnitude, got " + number(x));
        inputs_.eps[r - vr::eps_xx_imposed] = x;
        break;
      default:
        if (const Status s = set_stepper_setting(fn, r, x); s != Status::ok) return s;
    }
  }
  return Status::ok;
}

Status Instance::set_integer(const char* fn, const std::uint32_t vrs[], std::size_t n, const std::int32_t in[]) {
  THERMODEM_CHECK_SET(Type::integer)
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t x = in[k];
    switch (vrs[k]) {
      case vr::seed:
        if (x < 0) return error(fn, "seed must be >= 0, got " + std::to_string(x));
        parameters_.seed = x;
        break;
      case vr::threads:
        if (x < 0 || x > 4096) return error(fn, "threads must be in [0, 4096], got " + std::to_string(x));
        parameters_.threads = x;
        break;
      default:
        if (const Status s = set_stepper_setting(fn, vrs[k], x); s != Status::ok) return s;
    }
    stale_ = true;
  }
  return Status::ok;
}

Status Instance::set_string(const char* fn, const std::uint32_t vrs[], std::size_t n, const char* const in[]) {
  THERMODEM_CHECK_SET(Type::string)
  for (std::size_t k = 0; k < n; ++k) {
    if (!in[k]) return error(fn, std::string("null string for ") + find_variable(vrs[k])->name);
    const std::string x = in[k];
    if (vrs[k] == vr::boundary) {
      if (!dem::boundary_from_name(x, parameters_.stepper.boundary))
        return error(fn, "boundary must be " + dem::boundary_choices() + ", got '" + x + "'");
    } else if (vrs[k] == vr::relaxation) {
      if (!dem::relaxation_from_name(x, parameters_.stepper.relaxation))
        return error(fn, "relaxation must be " + dem::relaxation_choices() + ", got '" + x + "'");
    } else {
      if (x.empty()) return error(fn, "scenario must not be empty");
      parameters_.scenario = x;
    }
    stale_ = true;
  }
  return Status::ok;
}
#undef THERMODEM_CHECK_SET

// ---- FMU states ----

Snapshot Instance::snapshot() const {
  Snapshot s;
  s.mode = mode_;
  s.parameters = parameters_;
  s.inputs = inputs_;
  s.start_time_s = start_time_s_;
  s.stop_defined = stop_defined_;
  s.stop_time_s = stop_time_s_;
  if (stepper_ && !stale_) {
    s.checkpoint = dem::make_checkpoint(stepper_->engine(), stepper_->state(), scenario_text_, scenario_name_);
    s.checkpoint->meta.scenario_directory = scenario_directory_.string();
  }
  return s;
}

void Instance::restore(const Snapshot& s) {
  std::unique_ptr<dem::Stepper> stepper;
  dem::GuardSettings guards = guards_;
  if (s.checkpoint) {
    dem::Engine engine(s.checkpoint->engine, s.parameters.threads);
    stepper = std::make_unique<dem::Stepper>(std::move(engine), s.checkpoint->stepper);
    // The guards' thresholds of the scenario the state was built from, read again only when it
    // is not this instance's (a deserialized state of another instance). A scenario that no
    // longer reads here (a material file it names is not on this machine) does not stop the
    // restore: the state holds the whole sample; the default thresholds guard it then.
    if (s.checkpoint->scenario_text != scenario_text_) {
      try {
        guards = dem::parse_scenario(s.checkpoint->scenario_text, s.checkpoint->scenario_name,
                                     s.checkpoint->meta.scenario_directory)
                     .guards;
      } catch (const std::exception& e) {
        guards = dem::GuardSettings{};
        log(Status::warning, "logStatusWarning",
            "the restored state's scenario does not read here (" + std::string(e.what()) +
                "); its physics guards use the default thresholds");
      }
    }
  }
  mode_ = s.mode;
  parameters_ = s.parameters;
  inputs_ = s.inputs;
  start_time_s_ = s.start_time_s;
  stop_defined_ = s.stop_defined;
  stop_time_s_ = s.stop_time_s;
  stepper_ = std::move(stepper);
  stale_ = !stepper_;
  if (s.checkpoint) {
    scenario_text_ = s.checkpoint->scenario_text;
    scenario_name_ = s.checkpoint->scenario_name;
    scenario_directory_ = s.checkpoint->meta.scenario_directory;
  }
  guards_ = guards;
  arm_guards();
  refresh_outputs();
}

StateHandle::StateHandle() { AddressSet<StateHandle>::add(this); }
StateHandle::~StateHandle() { AddressSet<StateHandle>::remove(this); }
bool StateHandle::exists(const void* p) { return AddressSet<StateHandle>::contains(p); }

StateHandle* Instance::live_state(const char* fn, const void* state) {
  if (!state) {
    error(fn, "null FMU state");
    return nullptr;
  }
  const auto it = states_.find(state);
  if (it == states_.end()) {
    std::ostringstream why;
    why << "FMU state " << state;
    if (was_freed(state))
      why << " was freed already; it was not used";
    else if (StateHandle::exists(state))
      why << " is not a live state of instance '" << name_ << "' but a state of another instance; it was not used";
    else
      why << " is not a live state of instance '" << name_ << "' (a foreign pointer); it was not used";
    error(fn, why.str());
    return nullptr;
  }
  return it->second.get();
}

bool Instance::was_freed(const void* state) const {
  return std::any_of(freed_.begin(), freed_.end(), [&](const auto& h) { return h.get() == state; });
}

void* Instance::add_state(std::unique_ptr<StateHandle> h) {
  void* p = h.get();
  states_.emplace(p, std::move(h));
  return p;
}

void Instance::free_live_state(const void* state) {
  const auto it = states_.find(state);
  std::unique_ptr<StateHandle> shell = std::move(it->second);
  states_.erase(it);
  shell->snapshot = Snapshot{};  // releases the checkpoint and the bytes; the shell stays
  shell->bytes.reset();
  freed_.push_back(std::move(shell));
  if (freed_.size() > kFreedRemembered) freed_.pop_front();
}

Status Instance::get_state(const char* fn, void** state) {
  if (!require_mode(fn, {Mode::instantiated, Mode::initialization, Mode::step, Mode::terminated}))
    return Status::error;
  if (!state) return error(fn, "null FMU state pointer");
  try {
    if (*state) {  // overwrite a state handed out before
      StateHandle* h = live_state(fn, *state);
      if (!h) return Status::error;
      h->snapshot = snapshot();
      h->bytes.reset();
    } else {
      auto h = std::make_unique<StateHandle>();
      h->snapshot = snapshot();
      *state = add_state(std::move(h));
    }
  } catch (const std::exception& e) {
    return error(fn, e.what());
  }
  return Status::ok;
}

// Allowed in the error mode as well: after a step that returned Error the standard lets the
// master restore a state it took before (FMI 2.0.4 section 2.1.3, FMI 3.0 section 2.2.3).
Status Instance::set_state(const char* fn, void* state) {
  if (!require_mode(fn, {Mode::instantiated, Mode::initialization, Mode::step, Mode::terminated, Mode::error}))
    return Status::error;
  StateHandle* h = live_state(fn, state);
  if (!h) return Status::error;
  try {
    restore(h->snapshot);
  } catch (const std::exception& e) {
    return error(fn, std::string("cannot restore the state: ") + e.what());
  }
  log(Status::ok, "logEvents", std::string(fn) + ": restored, " + mode_name(mode_) + " at t = " + number(time()) + " s");
  return Status::ok;
}

// The standard passes the address of the master's state variable. Some masters (fmusim
// 0.0.39) pass the state itself: the argument is looked up first, and only when it is not a
// live state is it read as an address.
Status Instance::free_state(const char* fn, void** state) {
  if (!state) return Status::ok;  // nothing to free
  if (was_freed(state))
    return error(fn, "given the FMU state itself instead of its address, and that state was freed already");
  if (states_.count(state)) {
    free_live_state(state);
    log(Status::warning, "logStatusWarning",
        std::string(fn) + ": given the FMU state itself instead of the address of the variable that holds it; "
                          "freed it (the master's variable still holds the freed pointer)");
    // OK, not Warning: such masters (fmusim 0.0.39) stop at any status above OK, and the
    // state is freed as they meant it to be.
    return Status::ok;
  }
  if (StateHandle::exists(state))  // another instance's state itself: not read as an address
    return error(fn, "given a state of another instance than '" + name_ + "' itself; it was not used");
  if (!*state) return Status::ok;  // a null state: ignored, as the standard says
  if (!live_state(fn, *state)) return Status::error;
  free_live_state(*state);
  *state = nullptr;
  return Status::ok;
}

Status Instance::serialized_size(const char* fn, void* state, std::size_t* size) {
  StateHandle* h = live_state(fn, state);
  if (!h) return Status::error;
  if (!size) return error(fn, "null size pointer");
  try {
    if (!h->bytes) h->bytes = serialize_snapshot(h->snapshot);
  } catch (const std::exception& e) {
    return error(fn, e.what());
  }
  *size = h->bytes->size();
  return Status::ok;
}

Status Instance::serialize(const char* fn, void* state, std::byte* out, std::size_t size) {
  std::size_t need = 0;
  if (serialized_size(fn, state, &need) != Status::ok) return Status::error;
  if (!out) return error(fn, "null buffer");
  if (size < need)
    return error(fn, "buffer of " + std::to_string(size) + " bytes, the state needs " + std::to_string(need));
  const auto& bytes = *states_.at(state)->bytes;
  std::copy(bytes.begin(), bytes.end(), out);
  return Status::ok;
}

Status Instance::deserialize(const char* fn, const std::byte* in, std::size_t size, void** state) {
  if (!state) return error(fn, "null FMU state pointer");
  try {
    auto h = std::make_unique<StateHandle>();
    h->snapshot = deserialize_snapshot(in, size);
    h->bytes = std::vector<std::byte>(in, in + size);
    *state = add_state(std::move(h));
  } catch (const std::exception& e) {
    return error(fn, e.what());
  }
  return Status::ok;
}

}  // namespace thermodem::fmu
