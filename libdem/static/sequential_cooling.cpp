#include "thermodem/static/sequential_cooling.hpp"

#include "thermodem/static/static_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem {

namespace {

// The temperature aimed at is the scaling's for a ratio 1 + kOvershoot: inside the accepted
// window [1, 1 + kWindow] by a margin of its own far above the ratio's round-off (an
// equilibrium's residual is 1e-14 of its load).
constexpr double kOvershoot = 1e-8;
constexpr int kMaxCorrections = 12;

// Whether T has not yet reached T_b along a ramp of sign `direction`.
bool before(double T, double T_b, double direction) { return (T - T_b) * direction < 0; }

}  // namespace

// Each element's threshold ratio in the engine's last evaluation, and the largest over the
// elements that can still break: those below 1 after the last cascade (the ones at or over it
// have been through it and break nothing: their tensile half has no intact bond).
struct SequentialDilatometryRun::Ratios {
  std::vector<double> r;
  double max = -std::numeric_limits<double>::infinity();
  std::size_t at = 0;  // its element
};

SequentialDilatometryRun::SequentialDilatometryRun(Engine& engine, const DilatometryStage& stage,
                                                   const StageState* from, LinearMethod method)
    : engine_(engine), stage_(stage) {
  if (engine.failure_rule() != FailureRule::paper)
    throw std::invalid_argument(std::string("dilatometry: solver sequential applies the paper's failure rule; the "
                                            "scenario's failure.rule is ") +
                                kFailureRuleNames[static_cast<int>(engine.failure_rule())]);
  if (stage.control.on())
    throw std::invalid_argument("dilatometry: solver sequential has no loading rate to control (no rate_control)");
  if (!can_break(engine))
    throw std::invalid_argument("dilatometry: solver sequential needs a sample that can break (breaking on, a "
                                "finite sigma_f_mu); an elastic cooling is solver static's");
  s_ = dilatometry_start(engine, stage, from);
  ramp_ = ramp_increments(stage, s_.T_start_K);
  solver_ = std::make_unique<StaticSolver>(engine, method, std::vector<std::uint8_t>{}, true, /*all_bonds=*/true);
  solver_->hold_fragments(engine);
}

SequentialDilatometryRun::~SequentialDilatometryRun() {
  if (std::getenv("THERMODEM_STATIC_DEBUG") || std::getenv("THERMODEM_SEQUENTIAL_COUNTS"))
    std::fprintf(stderr, "sequential cooling: %zu events, %zu cascade re-solves, %zu solves, %zu Newton steps, "
                 "%zu CG iterations, %zu over threshold with nothing to break\n",
                 counts_.events, counts_.cascade_rounds, counts_.solves, counts_.newton,
                 solver_->inner_iterations(), counts_.stuck);
}

// The equilibrium at T: the motion since bonding scaled from the present temperature offset to
// T's (none at T0, where there is nothing to scale), then solved.
void SequentialDilatometryRun::equilibrate_at(double T) {
  const double T0 = engine_.reference_temperature(), offset = engine_.temperature() - T0;
  if (offset != 0 && T != engine_.temperature()) scale_motion(engine_, (T - T0) / offset);
  engine_.set_temperature(T);
  const StaticReport rep = solver_->equilibrate(engine_);
  ++counts_.solves;
  counts_.newton += static_cast<std::size_t>(rep.iterations);
}

// `live`: the elements that can still break (empty: those below 1 now).
SequentialDilatometryRun::Ratios SequentialDilatometryRun::ratios(const std::vector<bool>& live) const {
  Ratios q;
  const std::size_t n = engine_.elements().size();
  q.r.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    q.r[e] = engine_.threshold_ratio(static_cast<Index>(e));
    if ((live.empty() ? q.r[e] < 1.0 : live[e]) && q.r[e] > q.max) q.max = q.r[e], q.at = e;
  }
  return q;
}

// The paper's rule at the current equilibrium, then re-solved at the same temperature while it
// breaks anything.
void SequentialDilatometryRun::cascade() {
  for (;;) {
    const std::size_t broken = engine_.apply_failure();
    if (broken == 0) break;
    event_.broken += broken;
    solver_->hold_fragments(engine_);
    equilibrate_at(engine_.temperature());
    ++event_.rounds;
    ++counts_.cascade_rounds;
  }
}

void SequentialDilatometryRun::sample(double T_a, const Vec3& eps_a, double T_b, const Vec3& eps_b, bool to_end) {
  const double direction = stage_.delta_T_K;
  for (std::uint64_t j = s_.step + 1; j <= ramp_; ++j) {
    const double T = ramp_temperature(stage_, s_.T_start_K, j);
    if (!to_end && !before(T, T_b, direction)) break;
    const Vec3 eps = (to_end && j == ramp_) ? eps_b : Vec3(eps_a + (eps_b - eps_a) * ((T - T_a) / (T_b - T_a)));
    if (!s_.fits.empty()) add_fit_samples(stage_, s_, T, eps);
    s_.step = j;
  }
}

const char* SequentialDilatometryRun::step() {
  if (done()) return "dilatometry";
  event_ = Event{};
  const double T0 = engine_.reference_temperature(), direction = stage_.delta_T_K;
  const double T_end = ramp_temperature(stage_, s_.T_start_K, ramp_);
  // The stage's start: its equilibrium, and any element already over threshold breaks there.
  if (s_.step == 0 && engine_.temperature() == s_.T_start_K && engine_.broken_bonds() == s_.broken_start) {
    equilibrate_at(s_.T_start_K);
    cascade();
  }
  engine_.refresh_forces();  // the ratios of this state, whether continued or restored
  const double T_a = engine_.temperature();
  const Vec3 eps_a = s_.step == 0 && T_a == s_.T_start_K ? Vec3::Zero() : strain_now(engine_, s_);
  Ratios base = ratios({});
  std::vector<bool> live(base.r.size());
  for (std::size_t e = 0; e < live.size(); ++e) live[e] = base.r[e] < 1.0;
  counts_.stuck = static_cast<std::size_t>(std::count(live.begin(), live.end(), false));
  double T_base = T_a;
  if (T_a == T0) {  // stress-free: the ratios' slope from a probe a tenth of the stage in
    T_base = T_a + 0.1 * (T_end - T_a);
    equilibrate_at(T_base);
    base = ratios(live);
  }
  // The next event along the ramp: the largest ratio's element reaches 1 + kOvershoot.
  double T = T_end;
  if (base.max > 0) {
    const double T_hit = T0 + (T_base - T0) * (1.0 + kOvershoot) / base.max;
    if (before(T_hit, T_end, direction)) T = T_hit;
  }
  equilibrate_at(T);
  // Secant steps on the critical element's ratio (linear in T - T0 to O(strain)) until the
  // largest is in the window, or none reaches 1 by the stage's end.
  std::vector<double> last_r = std::move(base.r);
  double T_last = T_base;
  Ratios now = ratios(live);
  for (int k = 0;; ++k) {
    const bool hit = now.max >= 1.0 && now.max <= 1.0 + kWindow;
    const bool none = T == T_end && now.max < 1.0;
    if (hit || none) break;
    if (k == kMaxCorrections)
      throw std::runtime_error("dilatometry (solver sequential): the event after " + std::to_string(T_a) +
                               " K was not found to a ratio within 1e-6 in " + std::to_string(kMaxCorrections) +
                               " secant steps");
    const std::size_t c = now.at;  // the element nearest its threshold, or furthest past it
    double T_next = T + (1.0 + kOvershoot - now.r[c]) * (T - T_last) / (now.r[c] - last_r[c]);
    if (!before(T_next, T_end, direction)) T_next = T_end;
    T_last = T, last_r = std::move(now.r);
    T = T_next;
    equilibrate_at(T);
    now = ratios(live);
  }
  const Vec3 eps = strain_now(engine_, s_);
  if (now.max < 1.0) {  // no event before the stage's end: the equilibrium there is its last point
    sample(T_a, eps_a, T, eps, true);
    event_.ratio_after = now.max;
    return "dilatometry";
  }
  sample(T_a, eps_a, T, eps, false);
  event_.T_K = T;
  event_.ratio_at = now.max;
  if (s_.first_break_T_K == 0) s_.first_break_T_K = T;
  ++counts_.events;
  cascade();
  event_.ratio_after = ratios({}).max;
  return "dilatometry";
}

}  // namespace dem
