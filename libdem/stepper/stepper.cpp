#include "thermodem/stepper/stepper.hpp"

#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/stepper/ramp_control.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

const char* relaxation_name(Relaxation r) {
  switch (r) {
    case Relaxation::none: return "none";
    case Relaxation::hold: return "hold";
    case Relaxation::every_step: return "every_step";
  }
  return "?";
}

const char* boundary_name(Boundary b) {
  switch (b) {
    case Boundary::free: return "free";
    case Boundary::imposed_strain: return "imposed_strain";
  }
  return "?";
}

namespace {

// The value of an enumeration 0..count-1 whose name(value) is `name`.
template <class E>
bool from_name(const std::string& name, unsigned count, const char* (*name_of)(E), E& out) {
  for (unsigned k = 0; k < count; ++k)
    if (name == name_of(static_cast<E>(k))) {
      out = static_cast<E>(k);
      return true;
    }
  return false;
}

template <class E>
std::string choices(unsigned count, const char* (*name_of)(E)) {
  std::string t;
  for (unsigned k = 0; k < count; ++k)
    t += (k == 0 ? "'" : k + 1 == count ? " or '" : ", '") + std::string(name_of(static_cast<E>(k))) + "'";
  return t;
}

}  // namespace

bool relaxation_from_name(const std::string& name, Relaxation& out) {
  return from_name(name, kRelaxationCount, relaxation_name, out);
}
bool boundary_from_name(const std::string& name, Boundary& out) {
  return from_name(name, kBoundaryCount, boundary_name, out);
}
std::string relaxation_choices() { return choices(kRelaxationCount, relaxation_name); }
std::string boundary_choices() { return choices(kBoundaryCount, boundary_name); }

void validate(const StepperSettings& s) {
  for (const StepperSettingSpec& spec : stepper_setting_specs())
    if (const std::string why = range_error(spec, value_of(s, spec)); !why.empty())
      throw std::invalid_argument(std::string("stepper: ") + spec.key + " " + why);
  if (static_cast<unsigned>(s.relaxation) >= kRelaxationCount)
    throw std::invalid_argument("stepper: unknown relaxation mode");
  const RampControl& c = s.ramp_control;
  if (!(c.kinetic_ratio >= 0) || !std::isfinite(c.kinetic_ratio))
    throw std::invalid_argument("stepper: rate_control.kinetic_ratio must be finite and >= 0 (0: off), got " +
                                std::to_string(c.kinetic_ratio));
  if (!(c.min_fraction > 0 && c.min_fraction <= 1))
    throw std::invalid_argument("stepper: rate_control.min_fraction must be in (0, 1], got " +
                                std::to_string(c.min_fraction));
  validate(s.thermal, s.boundary);
  if (c.on() && s.boundary != Boundary::free)
    throw std::invalid_argument("stepper: rate control needs the free boundary (an imposed strain moves the faces "
                                "over the ramp's iterations, which a controlled ramp does not know in advance)");
}

Stepper::Stepper(Engine engine, const StepperSettings& settings) : engine_(std::move(engine)) {
  validate(settings);
  state_.settings = settings;
  state_.input_T_K = engine_.temperature();
  state_.reference_length = probe_box(engine_).length;
  state_.broken_start = engine_.broken_bonds();
  start_thermal(true);
}

Stepper::Stepper(Engine engine, StepperState state) : engine_(std::move(engine)), state_(std::move(state)) {
  validate(state_.settings);
  for (int f = 0; f < kFaceCount; ++f)  // the restored faces' own inputs, checked
    set_face_surroundings(static_cast<Face>(f), state_.input_faces.T_inf_K[f], state_.input_faces.h_W_per_m2_K[f]);
  start_thermal(false);
}

void Stepper::set_temperature(double kelvin) {
  if (!std::isfinite(kelvin) || kelvin <= 0)
    throw std::invalid_argument("stepper: temperature must be a finite value > 0 K, got " + std::to_string(kelvin));
  state_.input_T_K = kelvin;
}

void Stepper::set_imposed_strain(const double eps[3]) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(eps[a]) || std::fabs(eps[a]) >= 0.1)
      throw std::invalid_argument("stepper: imposed strain must be finite and below 0.1 in magnitude");
  std::copy(eps, eps + 3, state_.input_eps);
}

// Continues the ramp toward target_K (core/temperature_ramp.hpp): whole increments of
// max_dT_per_iteration from the ramp's anchor, then, if the target lies between two of them,
// one iteration at the target. A target within the snap of the sample's temperature is a
// hold: no iteration, and the next ramp starts from there; so does a reversal. Returns the
// ramp iterations.
std::uint64_t Stepper::ramp(double target_K) {
  StepperState& s = state_;
  const double dT = s.settings.max_dT_per_iteration_K;
  const double T = engine_.temperature();
  if (std::fabs(target_K - T) <= kRampSnap * dT) {
    s.ramp_direction = 0;
    impose_boundary(0);
    return 0;
  }
  if (s.settings.ramp_control.on()) return controlled_ramp(target_K);
  const std::int8_t direction = target_K > T ? 1 : -1;
  if (direction != s.ramp_direction) {
    s.ramp_anchor_K = T;
    s.ramp_increments = 0;
    s.ramp_direction = direction;
  }
  last_advance_.ramp_increments_before = s.ramp_increments;
  std::uint64_t n = 0;  // the iterations of this ramp, counted first for the faces' velocity
  for (std::uint64_t k = s.ramp_increments + 1;; ++k) {
    ++n;
    if (ramp_increment(s.ramp_anchor_K, target_K, dT, k).last) break;
  }
  impose_boundary(n);
  for (std::uint64_t k = s.ramp_increments + 1;; ++k) {
    const RampIncrement step = ramp_increment(s.ramp_anchor_K, target_K, dT, k);
    engine_.set_temperature(step.T_K);
    engine_.iterate();
    note_cracking(true);
    if (step.whole) s.ramp_increments = k;
    if (step.last) break;
  }
  return n;
}

// A controlled ramp (StepperSettings::ramp_control) from the sample's temperature toward
// target_K, each increment the largest while no bond of the sample is broken, then the one
// K / U asks for (core/temperature_ramp.hpp); returns its iterations.
// It has no anchor: the next ramp, of either kind, starts from the sample's temperature.
std::uint64_t Stepper::controlled_ramp(double target_K) {
  const StepperSettings& st = state_.settings;
  state_.ramp_direction = 0;
  std::uint64_t n = 0;
  for (bool last = false; !last; ++n) {
    const double elastic = refreshed_elastic_energy(engine_, state_.ramp_energy_J);
    const bool intact = engine_.broken_bonds() == 0;
    const double kinetic = intact && !state_.cracked ? 0.0 : engine_.kinetic_energy();
    if (state_.cracked) state_.kinetic_ratio.add(kinetic, elastic);  // as a controlled dilatometry: before the iteration
    const double dT = intact ? st.max_dT_per_iteration_K
                             : controlled_increment(st.max_dT_per_iteration_K, st.ramp_control, kinetic, elastic);
    const RampIncrement step = ramp_step(engine_.temperature(), target_K, dT);
    engine_.set_temperature(step.T_K);
    engine_.iterate();
    note_cracking(false);
    last = step.last;
  }
  return n;
}

// After a ramp iteration: whether a bond has broken since the stepper was made, and from then
// on the ramp iterations and (`sample`: a fixed ramp) K / U after every kRampEnergyEvery-th
// iteration of the engine, as a fixed dilatometry samples it. It reads the state only.
void Stepper::note_cracking(bool sample) {
  StepperState& s = state_;
  s.cracked = s.cracked || engine_.broken_bonds() > s.broken_start;
  if (!s.cracked) return;
  ++s.cracking_iterations;
  if (sample && engine_.iteration() % kRampEnergyEvery == 0)
    s.kinetic_ratio.add(engine_.kinetic_energy(), engine_.elastic_energy());
}

// In imposed-strain mode, moves S_a- and S_a+ (component a) so that the box lengths reach
// L_ref (1 + eps_a) over `iterations` iterations (at least one: a hold moves them in one).
// The faces then stay put (see advance()).
void Stepper::impose_boundary(std::uint64_t iterations) {
  if (state_.settings.boundary != Boundary::imposed_strain) return;
  const std::uint64_t n = std::max<std::uint64_t>(iterations, 1);
  const BoxProbe p = probe_box(engine_);
  const double dt = engine_.time_step();
  for (int a = 0; a < 3; ++a) {
    const double gap = state_.reference_length[a] * (1.0 + state_.input_eps[a]) - p.length[a];
    const double v = 0.5 * gap / (static_cast<double>(n) * dt);
    engine_.impose_face_velocity(static_cast<Face>(2 * a), a, -v);
    engine_.impose_face_velocity(static_cast<Face>(2 * a + 1), a, v);
  }
  if (iterations == 0) engine_.iterate();
}

// Iterates until, in kRelaxCalmIterations iterations in a row, no sigma changed by more than
// relax_sigma_tolerance_Pa and no eps by more than relax_eps_tolerance, or the cap.
void Stepper::relax() {
  const StepperSettings& st = state_.settings;
  StepperOutputs before = outputs();
  unsigned calm = 0;
  std::uint64_t k = 0;
  for (; k < st.relax_max_iterations && calm < kRelaxCalmIterations; ++k) {
    engine_.iterate();
    const StepperOutputs now = outputs();
    bool still = true;
    for (int a = 0; a < 3; ++a)
      still = still && std::fabs(now.sigma_Pa[a] - before.sigma_Pa[a]) <= st.relax_sigma_tolerance_Pa &&
              std::fabs(now.eps[a] - before.eps[a]) <= st.relax_eps_tolerance;
    calm = still ? calm + 1 : 0;
    before = now;
  }
  last_advance_.relax_iterations = k;
  last_advance_.relaxed = calm >= kRelaxCalmIterations;
}

void Stepper::advance(double master_dt_s) {
  if (!std::isfinite(master_dt_s) || master_dt_s < 0)
    throw std::invalid_argument("stepper: the master step must be finite and >= 0, got " + std::to_string(master_dt_s));
  last_advance_ = {};
  if (state_.settings.thermal.on) {
    thermal_advance(master_dt_s);
    record(master_dt_s);
    return;
  }
  const std::uint64_t ramped = ramp(state_.input_T_K);
  last_advance_.ramp_iterations = ramped;
  if (state_.settings.boundary == Boundary::imposed_strain)
    for (int a = 0; a < 3; ++a) {  // hold the faces where the ramp left them
      engine_.impose_face_velocity(static_cast<Face>(2 * a), a, 0.0);
      engine_.impose_face_velocity(static_cast<Face>(2 * a + 1), a, 0.0);
    }
  const Relaxation mode = state_.settings.relaxation;
  if (mode == Relaxation::every_step || (mode == Relaxation::hold && ramped == 0)) relax();
  record(master_dt_s);
}

// The advance's end: master time, and its record in the history.
void Stepper::record(double master_dt_s) {
  state_.master_time_s += master_dt_s;
  HistoryRecord r;
  r.master_dt_s = master_dt_s;
  r.input_T_K = state_.input_T_K;
  std::copy(state_.input_eps, state_.input_eps + 3, r.input_eps);
  r.thermal = state_.settings.thermal.on;
  r.input_T_inf_K = state_.input_T_inf_K;
  r.input_h_W_per_m2_K = state_.input_h_W_per_m2_K;
  r.input_faces = state_.input_faces;
  r.outputs = outputs();
  state_.history = extended(state_.history, r);
  last_record_ = r;
}

HistoryDigest extended(const HistoryDigest& d, const HistoryRecord& r) {
  const StepperOutputs& o = r.outputs;
  const double before[5] = {r.master_dt_s, r.input_T_K, r.input_eps[0], r.input_eps[1], r.input_eps[2]};
  const double after[7] = {o.T_K, o.sigma_Pa[0], o.sigma_Pa[1], o.sigma_Pa[2], o.eps[0], o.eps[1], o.eps[2]};
  const std::uint64_t counts[2] = {o.broken_bonds, o.bonds};
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the digest folds in little-endian words");
  std::uint64_t h = fnv1a(before, sizeof before, d.checksum);
  h = fnv1a(&o.master_time_s, sizeof o.master_time_s, h);
  h = fnv1a(&o.iteration, sizeof o.iteration, h);
  h = fnv1a(after, sizeof after, h);
  h = fnv1a(counts, sizeof counts, h);
  if (r.thermal) {
    const double field[4] = {r.input_T_inf_K, r.input_h_W_per_m2_K, o.T_min_K, o.T_max_K};
    h = fnv1a(field, sizeof field, h);
    if (r.input_faces.any()) {
      h = fnv1a(r.input_faces.T_inf_K, sizeof r.input_faces.T_inf_K, h);
      h = fnv1a(r.input_faces.h_W_per_m2_K, sizeof r.input_faces.h_W_per_m2_K, h);
    }
  }
  return {d.records + 1, h};
}

StepperOutputs Stepper::outputs() const {
  const BoxProbe p = probe_box(engine_);
  StepperOutputs o;
  o.master_time_s = state_.master_time_s;
  o.iteration = engine_.iteration();
  o.T_K = engine_.temperature();
  for (int a = 0; a < 3; ++a) {
    o.sigma_Pa[a] = p.stress[a];
    o.eps[a] = (p.length[a] - state_.reference_length[a]) / state_.reference_length[a];
  }
  o.broken_bonds = engine_.broken_bonds();
  o.crack_area_density_per_m = engine_.crack_area_density();
  o.dissipated_crack_area_density_per_m = engine_.dissipated_crack_area_density();
  o.bonds = engine_.bonds().size();
  o.softening_bonds = engine_.softening_bonds();
  o.cracking_kinetic_ratio = state_.kinetic_ratio.mean();
  thermal_outputs(o);
  return o;
}

}  // namespace dem
