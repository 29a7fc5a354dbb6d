#include "thermodem/virtual_tests/virtual_tests.hpp"

#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/stepper/ramp_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

const char* stage_kind_name(StageKind k) {
  switch (k) {
    case StageKind::dilatometry: return "dilatometry";
    case StageKind::tensile: return "tensile";
    case StageKind::relax: return "relax";
    case StageKind::schedule: return "schedule";
    case StageKind::thermal: return "thermal";
    case StageKind::none: break;
  }
  return "none";
}

namespace {

void notify(const StageObserver& observe, const char* stage) {
  if (observe) observe(stage);
}

}  // namespace

// The common start of a stage: where it starts from.
StageState start_of(const Engine& engine, StageKind kind) {
  StageState s;
  s.kind = kind;
  s.first_iteration = engine.iteration();
  s.T_start_K = engine.temperature();
  s.length_start = probe_box(engine).length;
  s.broken_start = engine.broken_bonds();
  return s;
}

const StageState& continued(const StageState& from, StageKind kind) {
  if (from.kind != kind)
    throw std::invalid_argument(std::string("stage state of a ") + stage_kind_name(from.kind) + " stage, not of a " +
                                stage_kind_name(kind) + " stage");
  return from;
}

// ---- dilatometry ----

std::uint64_t ramp_increments(const DilatometryStage& stage, double T0) {
  // The first k whose increment ends the ramp (core/temperature_ramp.hpp; within kRampSnap of
  // a whole number of increments that number, else one more).
  const double n = std::fabs(stage.delta_T_K) / stage.dT_per_iteration_K;
  std::uint64_t k = n > 1 ? static_cast<std::uint64_t>(std::ceil(n)) - 1 : 1;
  while (!ramp_increment(T0, T0 + stage.delta_T_K, stage.dT_per_iteration_K, k).last) ++k;
  return k;
}

double ramp_temperature(const DilatometryStage& stage, double T0, std::uint64_t k) {
  return ramp_increment(T0, T0 + stage.delta_T_K, stage.dT_per_iteration_K, k).T_K;
}

void add_fit_samples(const DilatometryStage& stage, StageState& s, double T, const Vec3& eps) {
  for (std::size_t f = 0; f < s.fits.size(); ++f) {
    const AlphaFit& range = stage.fits[f];
    if (T >= std::min(range.from_K, range.to_K) && T <= std::max(range.from_K, range.to_K)) s.fits[f].add(T, eps);
  }
}

DilatometryRun::DilatometryRun(Engine& engine, const DilatometryStage& stage, const StageState* from)
    : engine_(engine), stage_(stage) {
  if (stage.control.on() && !(stage.control.min_fraction > 0 && stage.control.min_fraction <= 1))
    throw std::invalid_argument("dilatometry: rate_control.min_fraction must be in (0, 1]");
  s_ = dilatometry_start(engine, stage, from);
  ramp_ = ramp_increments(stage, s_.T_start_K);
}

StageState dilatometry_start(const Engine& engine, const DilatometryStage& stage, const StageState* from) {
  if (stage.delta_T_K == 0 || !(stage.dT_per_iteration_K > 0))
    throw std::invalid_argument("dilatometry: delta_T_K must be non-zero and dT_per_iteration_K > 0");
  if (!from) {
    StageState s = start_of(engine, StageKind::dilatometry);
    s.fits.resize(stage.fits.size());
    return s;
  }
  const StageState& s = continued(*from, StageKind::dilatometry);
  if (s.fits.size() != stage.fits.size())
    throw std::invalid_argument("dilatometry: the stage state has " + std::to_string(s.fits.size()) +
                                " fits, the stage " + std::to_string(stage.fits.size()));
  return s;
}

bool DilatometryRun::done() const {
  if (stage_.control.on()) return s_.ramp_end_step > 0 && s_.step >= s_.ramp_end_step + stage_.relax_iterations;
  return s_.step >= ramp_ + stage_.relax_iterations;
}

// A controlled ramp's part: the temperature change done over the whole (ramp_ is then the
// fixed ramp's iteration count, the estimate of its own).
double DilatometryRun::fraction() const {
  const double total = static_cast<double>(ramp_ + stage_.relax_iterations);
  if (!stage_.control.on()) return static_cast<double>(s_.step) / total;
  if (s_.ramp_end_step > 0)
    return std::min(static_cast<double>(ramp_ + (s_.step - s_.ramp_end_step)) / total, 1.0);
  const double ramped = std::fabs(engine_.temperature() - s_.T_start_K) / std::fabs(stage_.delta_T_K);
  return ramped * static_cast<double>(ramp_) / total;
}

const char* DilatometryRun::step() {
  if (stage_.control.on()) return controlled_step();
  if (s_.step >= ramp_) {  // the relaxation after the ramp
    engine_.iterate();
    ++s_.step;
    return "dilatometry_relax";
  }
  const std::uint64_t k = s_.step + 1;
  // The Stepper's ramp (core/temperature_ramp.hpp): the same temperatures however it is cut.
  engine_.set_temperature(ramp_temperature(stage_, s_.T_start_K, k));
  engine_.iterate();
  record(true);
  // K / U while the sample cracks, sampled (it reads the state only: the ramp's bits stay the same)
  if (s_.first_break_T_K != 0 && engine_.iteration() % kRampEnergyEvery == 0)
    s_.kinetic_ratio.add(engine_.kinetic_energy(), engine_.elastic_energy());
  ++s_.step;
  return "dilatometry";
}

// A ramp iteration at the increment the state asks for (core/temperature_ramp.hpp: the
// largest until the stage's first break, then the one K / U asks for), then the record:
// a fit point at the first iteration past each multiple of dT_per_iteration_K from T_start
// (and at the last), so the fits weigh the temperatures as the fixed ramp's do.
const char* DilatometryRun::controlled_step() {
  if (s_.ramp_end_step > 0) {
    engine_.iterate();
    ++s_.step;
    return "dilatometry_relax";
  }
  const double dT_max = stage_.dT_per_iteration_K;
  const double kinetic = engine_.kinetic_energy();
  const double elastic = refreshed_elastic_energy(engine_, s_.ramp_energy_J);
  const bool cracked = engine_.broken_bonds() > s_.broken_start;
  const double dT = cracked ? controlled_increment(dT_max, stage_.control, kinetic, elastic) : dT_max;
  if (s_.first_break_T_K != 0) s_.kinetic_ratio.add(kinetic, elastic);  // K / U while the sample cracks
  if (dT < dT_max) ++s_.slow_steps;
  const RampIncrement inc = ramp_step(engine_.temperature(), s_.T_start_K + stage_.delta_T_K, dT);
  engine_.set_temperature(inc.T_K);
  engine_.iterate();
  const double passed = std::fabs(inc.T_K - s_.T_start_K) / dT_max;
  const auto grid = static_cast<std::uint64_t>(std::floor(passed + kRampSnap));
  record(grid > s_.ramp_grid || inc.last);
  s_.ramp_grid = std::max(s_.ramp_grid, grid);
  ++s_.step;
  if (inc.last) s_.ramp_end_step = s_.step;
  return "dilatometry";
}

// After a ramp iteration: the first break's temperature and, when `fit_point`, the fits' point.
void DilatometryRun::record(bool fit_point) {
  if (s_.first_break_T_K == 0 && engine_.broken_bonds() > s_.broken_start) s_.first_break_T_K = engine_.temperature();
  if (fit_point && !s_.fits.empty())
    add_fit_samples(stage_, s_, engine_.temperature(),
                    (probe_box(engine_).length - s_.length_start).cwiseQuotient(s_.length_start));
}

DilatometryResult DilatometryRun::result() const { return dilatometry_result(engine_, stage_, s_); }

DilatometryResult dilatometry_result(const Engine& engine, const DilatometryStage& stage, const StageState& s) {
  DilatometryResult r;
  r.T_start_K = s.T_start_K;
  r.T_end_K = s.T_start_K + stage.delta_T_K;
  r.length_start = s.length_start;
  r.broken_start = s.broken_start;
  r.first_break_T_K = s.first_break_T_K;
  r.length_end = probe_box(engine).length;
  const double dT = r.T_end_K - r.T_start_K;
  r.alpha_M = (r.length_end - r.length_start).cwiseQuotient(r.length_start) / dT;
  r.residual_force_ratio = residual_force_ratio(engine);
  r.iterations = engine.iteration() - s.first_iteration;
  r.broken_end = engine.broken_bonds();
  r.hydrostatic_matrix_Pa = mean_hydrostatic_stress(engine, Phase::matrix);
  r.hydrostatic_inclusion_Pa = mean_hydrostatic_stress(engine, Phase::inclusion);
  r.hydrostatic_inclusion_core_Pa = mean_core_hydrostatic_stress(engine, Phase::inclusion);
  for (std::size_t f = 0; f < s.fits.size(); ++f)
    r.fits.push_back({stage.fits[f], s.fits[f].slope(), s.fits[f].n});
  r.ramp_iterations = stage.control.on() ? s.ramp_end_step : ramp_increments(stage, s.T_start_K);
  r.slow_iterations = s.slow_steps;
  r.kinetic_ratio_peak = s.kinetic_ratio.peak;
  r.kinetic_ratio_mean = s.kinetic_ratio.mean();
  r.kinetic_ratio_samples = s.kinetic_ratio.n;
  return r;
}

DilatometryResult run_dilatometry(Engine& engine, const DilatometryStage& stage, const StageObserver& observe) {
  DilatometryRun run(engine, stage);
  while (!run.done()) notify(observe, run.step());
  return run.result();
}

// ---- tensile ----

Vec3 strain_from(const BoxProbe& p, const Vec3& reference_length) {
  return (p.length - reference_length).cwiseQuotient(reference_length);
}

TensileRun::TensileRun(Engine& engine, const TensileStage& stage, const StageState* from)
    : engine_(engine), stage_(stage) {
  if (!(stage.displacement_per_iteration_m > 0) || !(stage.max_strain > 0))
    throw std::invalid_argument("tensile: displacement_per_iteration_m and max_strain must be > 0");
  if (from) {
    s_ = continued(*from, StageKind::tensile);
    if (s_.fits.size() != 1) throw std::invalid_argument("tensile: the stage state must hold one fit");
  } else {
    const bool breaking_before = engine.breaking();
    if (stage.frozen) engine.set_breaking(false);
    s_ = start_of(engine, StageKind::tensile);
    s_.breaking_before = breaking_before;
    s_.fits.resize(1);  // sigma_xx against eps_xx over the loading up to the peak
    const double v = stage.displacement_per_iteration_m / engine.time_step();
    engine.impose_face_velocity(Face::x_minus, 0, -v);
    engine.impose_face_velocity(Face::x_plus, 0, v);
  }
  // Bound on the loading iterations: the faces alone would reach max_strain in half of it.
  const double needed = stage.max_strain * s_.length_start.x() / (2.0 * stage.displacement_per_iteration_m);
  cap_ = static_cast<std::uint64_t>(std::ceil(4.0 * needed)) + 100;
  done_ = s_.holding && s_.hold_step >= stage.hold_iterations;
}

const char* TensileRun::step() {
  if (s_.holding) {
    engine_.iterate();
    ++s_.hold_step;
    done_ = s_.hold_step >= stage_.hold_iterations;
    return "tensile_hold";
  }
  engine_.iterate();
  const BoxProbe p = probe_box(engine_);
  s_.eps = strain_from(p, s_.length_start);
  if (p.stress.x() > s_.peak_Pa) {
    s_.peak_Pa = p.stress.x();
    s_.eps_peak = s_.eps;
  }
  if (!s_.failed) s_.fits[0].add(s_.eps.x(), Vec3::Constant(p.stress.x()));
  // Figure 10c: a sudden drop of sigma_xx below (1 - failure_drop) of its peak.
  if (!s_.failed && engine_.broken_bonds() > s_.broken_start && p.stress.x() < (1.0 - stage_.failure_drop) * s_.peak_Pa) {
    s_.failed = true;
    s_.sigma_f_M_Pa = s_.peak_Pa;
    s_.strain_at_peak = s_.eps_peak.x();
  }
  ++s_.step;
  if ((s_.failed && stage_.stop_at_failure) || !(s_.step < cap_ && s_.eps.x() < stage_.max_strain)) end_loading();
  return "tensile";
}

double TensileRun::fraction() const {
  if (done_) return 1.0;
  const double loading = stage_.max_strain * s_.length_start.x() / (2.0 * stage_.displacement_per_iteration_m);
  const double total = loading + static_cast<double>(stage_.hold_iterations);
  if (!(total > 0)) return 0.0;
  if (s_.holding) return std::min((loading + static_cast<double>(s_.hold_step)) / total, 1.0);
  return std::clamp(s_.eps.x() / stage_.max_strain, 0.0, 1.0) * loading / total;
}

void TensileRun::end_loading() {
  engine_.impose_face_velocity(Face::x_minus, 0, 0.0);
  engine_.impose_face_velocity(Face::x_plus, 0, 0.0);
  s_.holding = true;
  done_ = s_.hold_step >= stage_.hold_iterations;
}

TensileResult TensileRun::finish() {
  if (!done_) throw std::logic_error("TensileRun::finish before the test is done");
  return tensile_result(engine_, s_);
}

TensileResult tensile_result(Engine& engine, const StageState& s) {
  const BoxProbe p = probe_box(engine);
  const Vec3 eps = strain_from(p, s.length_start);
  engine.release_constraints();
  engine.set_breaking(s.breaking_before);
  TensileResult r;
  r.failed = s.failed;
  r.sigma_f_M_Pa = s.sigma_f_M_Pa;
  r.strain_at_peak = s.strain_at_peak;
  // eq. (29) backwards: the mean face force (F_x- - F_x+) / 2 at the peak, over the lengths there.
  const Vec3 length_peak = s.length_start.cwiseProduct(Vec3::Ones() + s.eps_peak);
  r.peak_force_N = s.peak_Pa * length_peak.y() * length_peak.z();
  // Moduli from the elastic part: the end of loading, or the peak for a failed sample.
  const Vec3 e = r.failed ? s.eps_peak : eps;
  const double sigma = r.failed ? s.peak_Pa : p.stress.x();
  r.strain_xx = eps.x();
  r.strain_yy = eps.y();
  r.strain_zz = eps.z();
  r.stress_xx_Pa = p.stress.x();
  r.E_M_Pa = sigma / e.x();
  r.nu_My = -e.y() / e.x();
  r.nu_Mz = -e.z() / e.x();
  r.nu_M = 0.5 * (r.nu_My + r.nu_Mz);
  r.E_M_fit_Pa = s.fits[0].slope().x();
  r.iterations = engine.iteration() - s.first_iteration;
  r.broken_bonds = engine.broken_bonds() - s.broken_start;
  return r;
}

TensileResult run_tensile(Engine& engine, const TensileStage& stage, const StageObserver& observe) {
  TensileRun run(engine, stage);
  while (!run.done()) notify(observe, run.step());
  return run.finish();
}

// ---- relax ----

RelaxRun::RelaxRun(Engine& engine, const RelaxStage& stage, const StageState* from) : engine_(engine), stage_(stage) {
  s_ = from ? continued(*from, StageKind::relax) : start_of(engine, StageKind::relax);
}

double RelaxRun::fraction() const {
  return stage_.iterations > 0 ? static_cast<double>(s_.step) / static_cast<double>(stage_.iterations) : 1.0;
}

const char* RelaxRun::step() {
  engine_.iterate();
  ++s_.step;
  return "relax";
}

void run_relax(Engine& engine, const RelaxStage& stage, const StageObserver& observe) {
  RelaxRun run(engine, stage);
  while (!run.done()) notify(observe, run.step());
}

// ---- schedule ----

ScheduleRun::ScheduleRun(Stepper& stepper, const ScheduleStage& stage, const StageState* from)
    : stepper_(stepper), stage_(stage) {
  if (from) {
    s_ = continued(*from, StageKind::schedule);
  } else {
    s_ = start_of(stepper.engine(), StageKind::schedule);
    s_.master_time_s = stage.t_begin();
    s_.T_min_K = s_.T_max_K = s_.T_start_K;
    s_.records_start = stepper.state().history.records;
  }
}

bool ScheduleRun::done() const { return s_.master_time_s >= stage_.t_end(); }

double ScheduleRun::fraction() const {
  const double span = stage_.t_end() - stage_.t_begin();
  return span > 0 ? std::clamp((s_.master_time_s - stage_.t_begin()) / span, 0.0, 1.0) : 1.0;
}

void ScheduleRun::step() {
  const double t = s_.master_time_s, next = stage_.next_time(t);
  stepper_.set_temperature(stage_.temperature_at(next));
  stepper_.advance(next - t);
  s_.master_time_s = next;
  const double T = stepper_.engine().temperature();
  s_.T_min_K = std::min(s_.T_min_K, T);
  s_.T_max_K = std::max(s_.T_max_K, T);
  ++s_.step;
}

ScheduleResult ScheduleRun::result() const {
  const StepperOutputs o = stepper_.outputs();
  ScheduleResult r;
  r.T_start_K = s_.T_start_K;
  r.T_end_K = o.T_K;
  r.T_min_K = s_.T_min_K;
  r.T_max_K = s_.T_max_K;
  r.master_time_s = s_.master_time_s;
  r.advances = stepper_.state().history.records - s_.records_start;
  r.iterations = o.iteration - s_.first_iteration;
  r.broken_bonds = o.broken_bonds - s_.broken_start;
  std::copy(o.eps, o.eps + 3, r.strain_end);
  return r;
}

}  // namespace dem
