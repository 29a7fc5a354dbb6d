#include "stepper/stepper.hpp"

#include "probes/probes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

Stepper::Stepper(Engine engine, const StepperSettings& settings) : engine_(std::move(engine)) {
  if (!(settings.max_dT_per_iteration_K > 0))
    throw std::invalid_argument("stepper: max_dT_per_iteration_K must be > 0");
  if (!(settings.relax_kinetic_ratio > 0 && settings.relax_kinetic_ratio < 1))
    throw std::invalid_argument("stepper: relax_kinetic_ratio must be in (0, 1)");
  state_.settings = settings;
  state_.input_T_K = engine_.temperature();
  state_.reference_length = probe_box(engine_).length;
}

Stepper::Stepper(Engine engine, StepperState state) : engine_(std::move(engine)), state_(std::move(state)) {}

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

// Ramps the engine temperature to target_K in equal steps of at most max_dT_per_iteration;
// returns the number of ramp iterations.
std::uint64_t Stepper::ramp(double target_K) {
  const double T0 = engine_.temperature();
  const double dT = target_K - T0;
  const auto n = static_cast<std::uint64_t>(std::ceil(std::fabs(dT) / state_.settings.max_dT_per_iteration_K));
  impose_boundary(n);
  for (std::uint64_t k = 1; k <= n; ++k) {
    engine_.set_temperature(k == n ? target_K : T0 + dT * (static_cast<double>(k) / static_cast<double>(n)));
    engine_.iterate();
  }
  return n;
}

// In imposed-strain mode, moves S_a- and S_a+ (component a) so that the box lengths reach
// L_ref (1 + eps_a) over `iterations` iterations (at least one); the faces then stay put.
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
  // The velocities are cleared before relaxing (see advance()).
}

// Iterates until the kinetic energy falls below relax_kinetic_ratio times its peak in this
// advance, or the cap.
void Stepper::relax(double kinetic_peak) {
  const double limit = state_.settings.relax_kinetic_ratio * kinetic_peak;
  for (std::uint64_t k = 0; k < state_.settings.relax_max_iterations; ++k) {
    const double ke = engine_.kinetic_energy();
    if (ke <= limit) break;
    engine_.iterate();
  }
}

void Stepper::advance(double master_dt_s) {
  if (!std::isfinite(master_dt_s) || master_dt_s < 0)
    throw std::invalid_argument("stepper: the master step must be finite and >= 0, got " + std::to_string(master_dt_s));
  const double ke_before = engine_.kinetic_energy();
  ramp(state_.input_T_K);
  if (state_.settings.boundary == Boundary::imposed_strain)
    for (int a = 0; a < 3; ++a) {  // hold the faces where the ramp left them
      engine_.impose_face_velocity(static_cast<Face>(2 * a), a, 0.0);
      engine_.impose_face_velocity(static_cast<Face>(2 * a + 1), a, 0.0);
    }
  relax(std::max(ke_before, engine_.kinetic_energy()));
  state_.master_time_s += master_dt_s;
  HistoryRecord r;
  r.master_dt_s = master_dt_s;
  r.input_T_K = state_.input_T_K;
  std::copy(state_.input_eps, state_.input_eps + 3, r.input_eps);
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
  o.bonds = engine_.bonds().size();
  return o;
}

}  // namespace dem
