#include "thermodem/static/static_stages.hpp"

#include "thermodem/probes/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

bool can_break(const Engine& engine) {
  if (!engine.breaking()) return false;
  for (const Material& m : engine.materials())
    if (std::isfinite(m.sigma_f_mu_Pa)) return true;
  return false;
}

Vec3 strain_now(const Engine& engine, const StageState& s) { return strain_from(probe_box(engine), s.length_start); }

void scale_motion(Engine& engine, double ratio) {
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    const Vec3 x0 = el.reference_position.get(e);
    el.position.set(e, x0 + ratio * (el.position.get(e) - x0));
    const Eigen::AngleAxisd turn(el.orientation.get(e));
    el.orientation.set(e, Quat(Eigen::AngleAxisd(ratio * turn.angle(), turn.axis())));
  }
}

namespace {

// The ramp's increment nearest temperature T, within [1, ramp].
std::uint64_t increment_near(const DilatometryStage& stage, double T0, double T, std::uint64_t ramp) {
  const double k = std::round(std::fabs(T - T0) / stage.dT_per_iteration_K);
  return static_cast<std::uint64_t>(std::clamp(k, 1.0, static_cast<double>(ramp)));
}

// The largest ratio of an element's hydrostatic stress to its phase's threshold (eq. 14: it
// breaks at 1), over the elements whose phase can break.
double threshold_ratio(const Engine& engine) {
  double worst = -std::numeric_limits<double>::infinity();
  const ElementStore& el = engine.elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    const double sigma_f = engine.materials()[el.phase[e]].sigma_f_mu_Pa;
    if (std::isfinite(sigma_f)) worst = std::max(worst, engine.element_stress(static_cast<Index>(e)).trace() / 3.0 / sigma_f);
  }
  return worst;
}

}  // namespace

// ---- dilatometry ----

StaticDilatometryRun::StaticDilatometryRun(Engine& engine, const DilatometryStage& stage, const StageState* from,
                                           LinearMethod method)
    : engine_(engine), stage_(stage) {
  s_ = dilatometry_start(engine, stage, from);
  ramp_ = ramp_increments(stage, s_.T_start_K);
  breakable_ = can_break(engine);
  if (breakable_ && s_.step > 0) {  // past the static prefix: the explicit runner goes on
    explicit_ = std::make_unique<DilatometryRun>(engine, stage, &s_);
    return;
  }
  for (const AlphaFit& f : stage.fits) {
    const double lo = std::min(f.from_K, f.to_K), hi = std::max(f.from_K, f.to_K);
    const double T_end = s_.T_start_K + stage.delta_T_K;
    const double a = std::clamp(lo, std::min(s_.T_start_K, T_end), std::max(s_.T_start_K, T_end));
    const double b = std::clamp(hi, std::min(s_.T_start_K, T_end), std::max(s_.T_start_K, T_end));
    for (const double T : {a, b})  // the stage's start is no point to solve: its strain is 0
      if (T != s_.T_start_K) points_.push_back(increment_near(stage, s_.T_start_K, T, ramp_));
  }
  points_.push_back(ramp_);
  std::sort(points_.begin(), points_.end());
  points_.erase(std::unique(points_.begin(), points_.end()), points_.end());
  solver_ = std::make_unique<StaticSolver>(engine, method);
}

StaticDilatometryRun::~StaticDilatometryRun() = default;

bool StaticDilatometryRun::done() const { return explicit_ ? explicit_->done() : s_.step >= ramp_; }

const StageState& StaticDilatometryRun::state() const { return explicit_ ? explicit_->state() : s_; }

double StaticDilatometryRun::fraction() const {
  return explicit_ ? explicit_->fraction() : static_cast<double>(s_.step) / static_cast<double>(ramp_);
}

DilatometryResult StaticDilatometryRun::result() const {
  return explicit_ ? explicit_->result() : dilatometry_result(engine_, stage_, s_);
}

// The equilibrium at increment k > s_.step; the fits' samples of the increments after
// s_.step up to k, linear in T between the state now and the equilibrium.
void StaticDilatometryRun::solve_at(std::uint64_t k) {
  const double T_before = s_.step == 0 ? s_.T_start_K : engine_.temperature();
  const Vec3 eps_before = s_.step == 0 ? Vec3::Zero() : strain_now(engine_, s_);  // 0 at the start by definition
  const double T_k = ramp_temperature(stage_, s_.T_start_K, k);
  const double offset = T_before - engine_.reference_temperature();
  if (s_.step > 0 && offset != 0) scale_motion(engine_, (T_k - engine_.reference_temperature()) / offset);
  engine_.set_temperature(T_k);
  report_ = solver_->equilibrate(engine_);
  const Vec3 eps_k = strain_now(engine_, s_);
  if (!s_.fits.empty())
    for (std::uint64_t j = s_.step + 1; j <= k; ++j) {
      const double T = ramp_temperature(stage_, s_.T_start_K, j);
      const Vec3 eps = j == k ? eps_k : Vec3(eps_before + (eps_k - eps_before) * ((T - T_before) / (T_k - T_before)));
      add_fit_samples(stage_, s_, T, eps);
    }
  s_.step = k;
}

// The first break's temperature from the static solutions, then the equilibrium at the
// increment before it, from which the explicit runner continues. The threshold ratio is linear
// in dT to O(strain): secant steps on ratio(T) = 1 from the start and a probe a tenth of the
// stage in. (Not from the stage's end: there the unbroken sample is cooled far past its first
// break, and its equilibrium took 14 Newton steps of 1,500 CG iterations at 10,000 elements.)
void StaticDilatometryRun::prefix() {
  constexpr double kProbe = 0.1;
  const double T0 = s_.T_start_K, T_end = T0 + stage_.delta_T_K;
  double Ta = T0, ra = threshold_ratio(engine_), Tb = T0 + kProbe * stage_.delta_T_K;
  engine_.set_temperature(Tb);
  solver_->equilibrate(engine_);
  double rb = threshold_ratio(engine_);
  predicted_K_ = Tb;
  // To a change below 1e-3 of a ramp increment (the prediction picks an increment); a step past
  // the stage's end goes to the end, and no break there means none in the stage.
  for (int it = 0; it < 12 && rb != ra && std::fabs(rb - 1.0) >= 1e-12; ++it) {
    double T = Tb + (1.0 - rb) * (Tb - Ta) / (rb - ra);
    const bool past_end = (T - T_end) * stage_.delta_T_K >= 0;
    if (past_end) T = T_end;
    if (std::fabs(T - Tb) < 1e-3 * std::fabs(stage_.dT_per_iteration_K)) break;
    engine_.set_temperature(T);
    solver_->equilibrate(engine_);
    Ta = Tb, ra = rb, Tb = T, rb = threshold_ratio(engine_);
    predicted_K_ = T;
    if (past_end && rb < 1.0) {  // no break in the stage: static to its end
      predicted_K_ = 0;
      solve_at(ramp_);
      return;
    }
  }
  // The first increment at or past the prediction breaks; the one before is the last static one.
  std::uint64_t k = 0;
  while (k < ramp_ && (ramp_temperature(stage_, T0, k + 1) - predicted_K_) * (T_end - T0) < 0) ++k;
  if (k > 0) solve_at(k);
  else engine_.set_temperature(T0), solver_->equilibrate(engine_);
  explicit_ = std::make_unique<DilatometryRun>(engine_, stage_, &s_);
}

const char* StaticDilatometryRun::step() {
  if (explicit_) return explicit_->step();
  if (breakable_) prefix();
  else {
    const auto next = std::upper_bound(points_.begin(), points_.end(), s_.step);
    solve_at(next == points_.end() ? ramp_ : *next);
  }
  if (explicit_ || s_.step >= ramp_) solver_.reset();  // its last equilibrium: its memory freed
  return "dilatometry";
}

// ---- tensile ----

StaticTensileRun::StaticTensileRun(Engine& engine, const TensileStage& stage, const StageState* from,
                                   LinearMethod method)
    : engine_(engine), stage_(stage) {
  if (!(stage.max_strain > 0)) throw std::invalid_argument("tensile: max_strain must be > 0");
  if (from) {
    s_ = continued(*from, StageKind::tensile);
    if (s_.fits.size() != 1) throw std::invalid_argument("tensile: the stage state must hold one fit");
  } else {
    if (!stage.frozen && can_break(engine))
      throw std::invalid_argument("tensile: solver static needs frozen: true or a sample that cannot break "
                                  "(a destructive test is not linear)");
    const bool breaking_before = engine.breaking();
    if (stage.frozen) engine.set_breaking(false);
    s_ = start_of(engine, StageKind::tensile);
    s_.breaking_before = breaking_before;
    s_.fits.resize(1);
    engine.impose_face_velocity(Face::x_minus, 0, 0.0);  // held where they are
    engine.impose_face_velocity(Face::x_plus, 0, 0.0);
  }
  solver_ = std::make_unique<StaticSolver>(engine, method);
}

StaticTensileRun::~StaticTensileRun() = default;

const char* StaticTensileRun::step() {
  // Each face moves by half the strain step times the start length (eps_xx from the faces' means).
  const std::uint64_t k = s_.step + 1;
  const double half = 0.5 * (stage_.max_strain / kPoints) * s_.length_start.x();
  ElementStore& el = engine_.mutable_elements();
  for (const Index e : engine_.faces()[static_cast<int>(Face::x_minus)]) el.position.x[e] -= half;
  for (const Index e : engine_.faces()[static_cast<int>(Face::x_plus)]) el.position.x[e] += half;
  report_ = solver_->equilibrate(engine_);
  const BoxProbe p = probe_box(engine_);
  s_.eps = strain_from(p, s_.length_start);
  if (p.stress.x() > s_.peak_Pa) {
    s_.peak_Pa = p.stress.x();
    s_.eps_peak = s_.eps;
  }
  s_.fits[0].add(s_.eps.x(), Vec3::Constant(p.stress.x()));
  s_.step = k;
  if (k >= static_cast<std::uint64_t>(kPoints)) s_.holding = true, solver_.reset();  // no hold: at rest already
  return "tensile";
}

TensileResult StaticTensileRun::finish() {
  if (!done()) throw std::logic_error("StaticTensileRun::finish before the test is done");
  return tensile_result(engine_, s_);
}

}  // namespace dem
