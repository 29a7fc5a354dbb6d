#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace dem {
namespace {

std::string face_key(int f) { return std::string("faces.") + kFaceNames[f]; }

void check_function(const TimeFunction& fn, const std::string& key) {
  if (fn.points.empty()) throw std::invalid_argument(key + ": no value given");
  for (std::size_t k = 0; k < fn.points.size(); ++k) {
    if (!std::isfinite(fn.points[k].first) || !std::isfinite(fn.points[k].second))
      throw std::invalid_argument(key + ": point " + std::to_string(k) + " is not finite");
    if (k > 0 && !(fn.points[k].first > fn.points[k - 1].first))
      throw std::invalid_argument(key + ": the times must increase strictly (point " + std::to_string(k) + ")");
  }
}

// The field's smallest and largest values.
std::pair<double, double> range_of(const std::vector<double>& T) {
  const auto [lo, hi] = std::minmax_element(T.begin(), T.end());
  return {*lo, *hi};
}

}  // namespace

ThermalSettings thermal_settings_at(const ThermalStage& stage, double t_s) {
  ThermalSettings s;
  s.scheme = static_cast<ThermalScheme>(stage.scheme);
  s.broken_conductance_fraction = stage.broken_conductance_fraction;
  for (int f = 0; f < kFaceCount; ++f) {
    const ThermalFaceSpec& spec = stage.faces[f];
    FaceBoundary& b = s.faces[f];
    b.kind = static_cast<FaceCondition>(spec.kind);
    if (b.kind == FaceCondition::flux) b.q_W_per_m2 = spec.value.at(t_s);
    else if (b.kind != FaceCondition::adiabatic) b.T_K = spec.value.at(t_s);
    if (b.kind == FaceCondition::convection) b.h_W_per_m2_K = spec.h.at(t_s);
  }
  return s;
}

void check_thermal_stage(const ThermalStage& stage) {
  if (!(stage.duration_s > 0) || !std::isfinite(stage.duration_s))
    throw std::invalid_argument("duration_s must be finite and > 0");
  if (!(stage.time_step_s >= 0) || !std::isfinite(stage.time_step_s))
    throw std::invalid_argument("time_step_s must be finite and >= 0");
  if (stage.scheme > 1) throw std::invalid_argument("scheme must be explicit or implicit");
  if (stage.scheme == static_cast<std::uint8_t>(ThermalScheme::implicit_euler) && !(stage.time_step_s > 0))
    throw std::invalid_argument("time_step_s must be > 0 with the implicit scheme");
  if (!(stage.broken_conductance_fraction >= 0 && stage.broken_conductance_fraction <= 1))
    throw std::invalid_argument("broken_conductance_fraction must be in [0, 1]");
  if (!(stage.initial_T_K >= 0) || !std::isfinite(stage.initial_T_K))
    throw std::invalid_argument("initial_T_K must be finite and > 0 when given");
  for (int f : stage.held_faces)
    if (f < 0 || f >= kFaceCount) throw std::invalid_argument("held_faces: not a face (" + std::to_string(f) + ")");
  for (int f = 0; f < kFaceCount; ++f) {
    const ThermalFaceSpec& spec = stage.faces[f];
    if (spec.kind > static_cast<std::uint8_t>(FaceCondition::convection))
      throw std::invalid_argument(face_key(f) + ": unknown condition");
    if (spec.kind == static_cast<std::uint8_t>(FaceCondition::adiabatic)) continue;
    const char* value = spec.kind == static_cast<std::uint8_t>(FaceCondition::flux)          ? ".q_W_per_m2"
                        : spec.kind == static_cast<std::uint8_t>(FaceCondition::temperature) ? ".T_K"
                                                                                             : ".T_inf_K";
    check_function(spec.value, face_key(f) + value);
    if (spec.kind == static_cast<std::uint8_t>(FaceCondition::convection))
      check_function(spec.h, face_key(f) + ".h_W_per_m2_K");
  }
}

ThermalRun::ThermalRun(Engine& engine, const ThermalStage& stage, const StageState* from, Equilibrate equilibrate)
    : engine_(engine), stage_(stage), equilibrate_(std::move(equilibrate)) {
  check_thermal_stage(stage);
  if (stage.mechanics == StageSolver::static_equilibrium && !equilibrate_)
    throw std::invalid_argument("mechanics static: no static solver given");
  if (from) {
    s_ = continued(*from, StageKind::thermal);
    if (engine.temperature_field().size() != engine.elements().size())
      throw std::invalid_argument("thermal stage continued on an engine without a temperature field");
  } else {
    if (stage.initial_T_K > 0) engine.set_temperature_field(std::vector<double>(engine.elements().size(), stage.initial_T_K));
    else if (engine.temperature_field().empty())
      engine.set_temperature_field(std::vector<double>(engine.elements().size(), engine.temperature()));
    s_ = start_of(engine, StageKind::thermal);
    std::tie(s_.T_min_K, s_.T_max_K) = range_of(engine.temperature_field());
    s_.breaking_before = engine.breaking();
    if (stage.frozen) engine.set_breaking(false);
    for (int f : stage.held_faces) engine.impose_face_velocity(static_cast<Face>(f), f / 2, 0.0);
  }
  net_ = std::make_unique<ThermalNetwork>(engine, thermal_settings_at(stage, 0), engine.threads());
  dt_ = stage.time_step_s > 0 ? stage.time_step_s : net_->explicit_time_step();
  if (!std::isfinite(dt_) || !(dt_ > 0)) throw std::invalid_argument("time_step_s: no stable explicit step (no conductance?)");
  // The steps land on duration_s: the last one shortened (within a millionth of a step: none).
  steps_ = static_cast<std::uint64_t>(std::ceil(stage.duration_s / dt_ - 1e-6));
}

ThermalRun::~ThermalRun() = default;

double ThermalRun::time_after(std::uint64_t k) const {
  return k >= steps_ ? stage_.duration_s : static_cast<double>(k) * dt_;
}

const char* ThermalRun::step() {
  const double t0 = time_after(s_.step), t1 = time_after(s_.step + 1);
  const ThermalSettings at = thermal_settings_at(stage_, t1);  // backward Euler: the conditions at the step's end
  for (int f = 0; f < kFaceCount; ++f)
    if (stage_.faces[f].value.points.size() > 1 || stage_.faces[f].h.points.size() > 1)
      net_->set_face(static_cast<Face>(f), at.faces[f]);
  net_->step(engine_, t1 - t0);
  const auto [lo, hi] = range_of(engine_.temperature_field());
  s_.T_min_K = std::min(s_.T_min_K, lo);
  s_.T_max_K = std::max(s_.T_max_K, hi);
  const std::size_t broken = engine_.broken_bonds();
  if (equilibrate_ && stage_.mechanics == StageSolver::static_equilibrium) equilibrate_(engine_);
  engine_.iterate(stage_.iterations_per_step);
  if (engine_.broken_bonds() != broken) {
    net_->update_broken(engine_.bonds().broken);
    if (s_.first_break_time_s < 0) s_.first_break_time_s = t1;
  }
  ++s_.step;
  return "thermal";
}

ThermalResult ThermalRun::finish() {
  if (stage_.frozen) engine_.set_breaking(s_.breaking_before);
  if (!stage_.held_faces.empty()) engine_.release_constraints();
  ThermalResult r;
  r.duration_s = stage_.duration_s;
  r.time_step_s = dt_;
  r.steps = s_.step;
  r.iterations = engine_.iteration() - s_.first_iteration;
  r.broken_bonds = engine_.broken_bonds() - s_.broken_start;
  r.T_start_K = s_.T_start_K;
  r.T_end_K = engine_.temperature();
  r.T_min_K = s_.T_min_K;
  r.T_max_K = s_.T_max_K;
  r.heat_capacity_J_per_K = net_->total_capacity();
  for (std::size_t e = 0; e < engine_.elements().size(); ++e) r.volume_m3 += engine_.element_volume(static_cast<Index>(e));
  for (int f = 0; f < kFaceCount; ++f) r.outer_face_area_m2 += net_->face_area(static_cast<Face>(f));
  r.first_break_time_s = s_.first_break_time_s;
  return r;
}

}  // namespace dem
