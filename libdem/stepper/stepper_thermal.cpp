// The Stepper's thermal mode (StepperSettings::thermal, docs/thermal.md "The stepper in thermal
// mode"): conduction through the bond network in thermal steps on a fixed grid of master time,
// the faces the settings name in convection with the surroundings (the inputs T_inf and h, and
// each face's own over them: FaceInputs), and
// the mechanics brought to its quasi-static state after each thermal step, as the thermal stage
// does it (virtual_tests/thermal_stage.hpp).
#include "thermodem/stepper/stepper.hpp"

#include "thermodem/core/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

// A master time within kThermalGridSnap of a thermal step's grid point k dt is that point, so a
// master that steps in whole thermal steps gives the uncut run's steps, and the thermal stage's.
constexpr double kThermalGridSnap = 1e-6;

std::uint64_t grid_index(double t, double dt) { return static_cast<std::uint64_t>(std::llround(t / dt)); }

double on_grid(double t, double dt) {
  const double g = static_cast<double>(grid_index(t, dt)) * dt;
  return std::fabs(t - g) <= kThermalGridSnap * dt ? g : t;
}

// Face f's surroundings: its own inputs where it has them, else the all-faces ones.
FaceBoundary surroundings(const StepperState& s, int f) {
  FaceBoundary b;
  b.kind = FaceCondition::convection;
  b.T_K = s.input_faces.T_inf_on(f, s.input_T_inf_K);
  b.h_W_per_m2_K = s.input_faces.h_on(f, s.input_h_W_per_m2_K);
  return b;
}

std::string listed_faces(std::uint8_t faces) {
  std::string t;
  for (int f = 0; f < kFaceCount; ++f)
    if (faces >> f & 1u) t += (t.empty() ? "" : ", ") + std::string(kFaceNames[f]);
  return t;
}

}  // namespace

bool FaceInputs::any() const {
  for (int f = 0; f < kFaceCount; ++f)
    if (T_inf_K[f] != kFollowT_inf_K || h_W_per_m2_K[f] != kFollowH) return true;
  return false;
}

std::string face_input_name(int f, bool h) { return (h ? "h_" : "T_inf_") + std::string(kFaceNames[f]); }

std::string face_input_error(const ThermalStepping& th, int f, bool h, double value) {
  const std::string name = face_input_name(f, h);
  const std::string got = ", got " + shortest_text(value);
  if (!std::isfinite(value)) return name + " must be finite" + got;
  if (h ? value == kFollowH : value == kFollowT_inf_K) return "";
  if (h ? !(value >= 0) : !(value > 0))
    return name + (h ? " must be >= 0 W/(m2.K), or -1 to follow h" : " must be > 0 K, or 0 to follow T_inf") + got;
  if (!th.on)
    return name + ": the stepper is in uniform mode (the scenario has no stepper.thermal), so face " + kFaceNames[f] +
           " exchanges no heat; only the follow value " + (h ? "-1" : "0") + " is taken" + got;
  if (!(th.faces >> f & 1u))
    return name + ": face " + kFaceNames[f] + " is not in convection (the scenario's stepper.thermal.faces lists " +
           listed_faces(th.faces) + "); only the follow value " + (h ? "-1" : "0") + " is taken" + got;
  return "";
}

void validate(const ThermalStepping& th, Boundary boundary) {
  if (!th.on) return;
  const auto bad = [](const std::string& why) { throw std::invalid_argument("stepper: thermal." + why); };
  if (!(th.time_step_s > 0) || !std::isfinite(th.time_step_s))
    bad("time_step_s must be finite and > 0, got " + std::to_string(th.time_step_s));
  if (th.scheme > 1) bad("scheme must be explicit or implicit");
  if (!(th.broken_conductance_fraction >= 0 && th.broken_conductance_fraction <= 1))
    bad("broken_conductance_fraction must be in [0, 1], got " + std::to_string(th.broken_conductance_fraction));
  if (th.faces == 0 || th.faces > 0x3f) bad("faces must name at least one of the six box faces");
  if (!(th.initial_T_K >= 0) || !std::isfinite(th.initial_T_K))
    bad("initial_T_K must be finite and > 0 when given, got " + std::to_string(th.initial_T_K));
  if (boundary != Boundary::free)
    bad("the thermal mode needs the free boundary (its mechanics runs per thermal step, not over a ramp)");
}

namespace {
// The network's settings: the faces in convection at the inputs.
ThermalSettings network_settings(const StepperState& s) {
  const ThermalStepping& th = s.settings.thermal;
  ThermalSettings t;
  t.scheme = static_cast<ThermalScheme>(th.scheme);
  t.broken_conductance_fraction = th.broken_conductance_fraction;
  for (int f = 0; f < kFaceCount; ++f)
    if (th.faces >> f & 1u) t.faces[f] = surroundings(s, f);
  return t;
}
}  // namespace

void Stepper::start_thermal(bool fresh) {
  if (!state_.settings.thermal.on) return;
  const std::size_t n = engine_.elements().size();
  if (fresh) {
    const double T0 = state_.settings.thermal.initial_T_K;
    if (T0 > 0)
      engine_.set_temperature_field(std::vector<double>(n, T0));
    else if (engine_.temperature_field().empty())
      engine_.set_temperature_field(std::vector<double>(n, engine_.temperature()));
    state_.input_T_inf_K = engine_.temperature();
    state_.input_h_W_per_m2_K = 0;
  } else if (engine_.temperature_field().size() != n) {
    throw std::invalid_argument("stepper: a thermal-mode state on an engine without a temperature field");
  }
  net_ = std::make_unique<ThermalNetwork>(engine_, network_settings(state_), engine_.threads());
}

void Stepper::set_surroundings(double T_inf_K, double h_W_per_m2_K) {
  if (!std::isfinite(T_inf_K) || !(T_inf_K > 0))
    throw std::invalid_argument("stepper: T_inf must be a finite value > 0 K, got " + std::to_string(T_inf_K));
  if (!std::isfinite(h_W_per_m2_K) || !(h_W_per_m2_K >= 0))
    throw std::invalid_argument("stepper: h must be a finite value >= 0 W/(m2 K), got " + std::to_string(h_W_per_m2_K));
  state_.input_T_inf_K = T_inf_K;
  state_.input_h_W_per_m2_K = h_W_per_m2_K;
}

void Stepper::set_face_surroundings(Face face, double T_inf_K, double h_W_per_m2_K) {
  const int f = static_cast<int>(face);
  if (f < 0 || f >= kFaceCount) throw std::invalid_argument("stepper: no box face " + std::to_string(f));
  for (const bool h : {false, true})
    if (const std::string why = face_input_error(state_.settings.thermal, f, h, h ? h_W_per_m2_K : T_inf_K); !why.empty())
      throw std::invalid_argument("stepper: " + why);
  state_.input_faces.T_inf_K[f] = T_inf_K;
  state_.input_faces.h_W_per_m2_K[f] = h_W_per_m2_K;
}

// From master time t0 to t0 + h: the thermal steps between the grid points k dt inside, the
// first from t0 and the last to t0 + h (each snapped to a grid point within kThermalGridSnap dt).
void Stepper::thermal_advance(double master_dt_s) {
  const ThermalStepping& th = state_.settings.thermal;
  for (int f = 0; f < kFaceCount; ++f) {
    const FaceBoundary b = surroundings(state_, f);
    const FaceBoundary& now = net_->settings().faces[f];
    if ((th.faces >> f & 1u) && (now.T_K != b.T_K || now.h_W_per_m2_K != b.h_W_per_m2_K))
      net_->set_face(static_cast<Face>(f), b);
  }
  const double dt = th.time_step_s;
  const double end = on_grid(state_.master_time_s + master_dt_s, dt);
  double from = on_grid(state_.master_time_s, dt);
  for (std::uint64_t k = static_cast<std::uint64_t>(std::floor(from / dt + kThermalGridSnap)) + 1; from < end; ++k) {
    const double grid = static_cast<double>(k) * dt;
    const double to = grid < end - kThermalGridSnap * dt ? grid : end;
    thermal_step(to - from);
    from = to;
  }
}

// One thermal step of dt, then the explicit iterations (thermal_stage.cpp's step()).
void Stepper::thermal_step(double dt) {
  net_->step(engine_, dt);
  const std::size_t broken = engine_.broken_bonds();
  engine_.iterate(state_.settings.thermal.iterations_per_step);
  if (engine_.broken_bonds() != broken) net_->update_broken(engine_.bonds().broken);
  last_advance_.thermal_steps += 1;
}

// The field's range and its mean over the box faces (each element's share of the faces as
// weight), or the uniform temperature.
void Stepper::thermal_outputs(StepperOutputs& o) const {
  const std::vector<double>& T = engine_.temperature_field();
  if (T.empty()) {
    o.T_min_K = o.T_max_K = o.T_face_K = o.T_K;
    return;
  }
  const auto [lo, hi] = std::minmax_element(T.begin(), T.end());
  o.T_min_K = *lo;
  o.T_max_K = *hi;
  if (!net_) {
    o.T_face_K = o.T_K;
    return;
  }
  double area = 0, sum = 0;
  for (int f = 0; f < kFaceCount; ++f)
    for (const FaceTerm& t : net_->face_terms(static_cast<Face>(f))) {
      area += t.area_m2;
      sum += t.area_m2 * T[t.element];
    }
  o.T_face_K = area > 0 ? sum / area : o.T_K;
}

}  // namespace dem
