// fmu::Instance: FMU states (get, set, free, serialize, deserialize): the snapshot of the
// instance, its restore, and the set of states handed out, against which every state pointer
// from the master is checked before it is used. The byte codec: fmu/snapshot.cpp.
#include "fmu/instance.hpp"

#include "thermodem/core/number_text.hpp"
#include "thermodem/setup/stepper_factory.hpp"

#include <algorithm>
#include <sstream>

namespace thermodem::fmu {

namespace fs = std::filesystem;

Snapshot Instance::snapshot() const {
  Snapshot s;
  s.mode = mode_;
  s.parameters = parameters_;
  s.inputs = inputs_;
  s.start_time_s = start_time_s_;
  s.stop_defined = stop_defined_;
  s.stop_time_s = stop_time_s_;
  if (stepper_ && !stale_) s.checkpoint = dem::checkpoint_of(*stepper_, scenario_);
  return s;
}

void Instance::restore(const Snapshot& s) {
  std::optional<dem::ScenarioStepper> opened;
  if (s.checkpoint) {
    // Where the state's scenario resolves its files: a scenario given relative to the resources
    // folder is read from this instance's (a state serialized by another process, whose FMU was
    // unzipped to another folder, finds its sample here); an absolute one where it was.
    dem::Checkpoint c = *s.checkpoint;
    if (fs::path(s.parameters.scenario).is_relative() && !resources_.empty())
      c.meta.scenario_directory = scenario_file(s.parameters.scenario).parent_path().string();
    // The guards' thresholds of the scenario the state was built from. A scenario that no
    // longer reads here (a material file it names is not on this machine) does not stop the
    // restore: the state holds the whole sample; the default thresholds guard it then.
    opened.emplace(dem::stepper_from_checkpoint(std::move(c), s.parameters.threads));
    if (!opened->guards_note.empty())
      log(Status::warning, "logStatusWarning",
          "the restored state's scenario does not read here (" + opened->guards_note +
              "); its physics guards use the default thresholds");
  }
  mode_ = s.mode;
  parameters_ = s.parameters;
  inputs_ = s.inputs;
  start_time_s_ = s.start_time_s;
  stop_defined_ = s.stop_defined;
  stop_time_s_ = s.stop_time_s;
  if (opened) {
    stepper_ = std::make_unique<dem::Stepper>(std::move(opened->stepper));
    scenario_ = std::move(opened->scenario);
    guards_ = opened->guards;
  } else {
    stepper_.reset();
  }
  stale_ = !stepper_;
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
  log(Status::ok, "logEvents", std::string(fn) + ": restored, " + mode_name(mode_) + " at t = " + dem::shortest_text(time()) + " s");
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
