#include "driver/run_guards.hpp"

#include "driver/run_start.hpp"

#include "thermodem/thermal/conduction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <variant>

namespace thermodem {
namespace {

std::string num(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

}  // namespace

Guards::Guards(const dem::Scenario& sc, Progress& progress, std::vector<dem::GuardWarning> scenario_warnings)
    : sc_(sc),
      progress_(progress),
      every_(std::max<std::size_t>(sc.output.every_iterations, 1)),
      scenario_warnings_(std::move(scenario_warnings)) {}

void Guards::stage(std::size_t k, const char* name, const dem::Engine& engine) {
  if (!scenario_checked_ && !sc_.stages.empty()) {  // the scenario's own, recorded as stage 0's
    scenario_checked_ = true;
    stage_ = 0;
    name_ = dem::stage_kind_name(kind_of(sc_.stages[0]));
    for (const dem::GuardWarning& w : scenario_warnings_)
      warn(engine.iteration(), w.quantity, w.value, w.threshold, w.message);
  }
  stage_ = k;
  name_ = name;
  // The loads' largest values over the scenario's stages (EnergyGuard): the temperatures they
  // go through, the tensile tests' strains.
  double T = sc_.initial_temperature_K, dT = 0, strain = 0;
  auto reach = [&](double T_K) { dT = std::max(dT, std::fabs(T_K - engine.reference_temperature())); };
  reach(T);
  for (const dem::Stage& s : sc_.stages) {
    if (const auto* d = std::get_if<dem::DilatometryStage>(&s)) reach(T += d->delta_T_K);
    if (const auto* t = std::get_if<dem::TensileStage>(&s)) strain = std::max(strain, t->max_strain);
    if (const auto* st = std::get_if<dem::ScheduleStage>(&s))
      for (const dem::SchedulePoint& p : st->points) reach(T = p.T_K);
    if (const auto* th = std::get_if<dem::ThermalStage>(&s)) {  // its start and its faces' temperatures
      if (th->initial_T_K > 0) reach(T = th->initial_T_K);
      for (const dem::ThermalFaceSpec& f : th->faces)
        if (const auto c = static_cast<dem::FaceCondition>(f.kind);
            c == dem::FaceCondition::temperature || c == dem::FaceCondition::convection)
          for (const auto& p : f.value.points) reach(p.second);
    }
  }
  energy_.emplace(engine, dT, strain);
  step_.reset();
}

void Guards::after_advance(const dem::Stepper& stepper) {
  if (!step_) {
    const std::string stage = "stages[" + std::to_string(stage_) + "]." + name_ + ".";
    step_.emplace(stepper.engine(), sc_.guards,
                  [stage](const dem::StepperSettingSpec& spec) { return stage + spec.key; }, stage + "rate_control");
  }
  for (const dem::GuardWarning& w : step_->after_advance(stepper))
    warn(stepper.engine().iteration(), w.quantity, w.value, w.threshold, w.message);
}

void Guards::check(const dem::Engine& engine) {
  check_fatal(engine);
  if (!energy_) return;
  if (const auto x = energy_->excess(engine, sc_.guards.kinetic_energy_factor))
    warn(engine.iteration(), "kinetic_energy_J", x->kinetic_J, x->limit_J, x->message);
}

void Guards::check_fatal(const dem::Engine& engine) {
  try {
    dem::check_state(engine, sc_.guards.escape_fraction);
  } catch (const dem::PhysicsFault& e) {
    progress_.finish();
    throw dem::PhysicsFault("stage " + std::to_string(stage_) + " (" + name_ + "), " + e.what() +
                            "; the run stopped" + (last_checkpoint_.empty() ? ", no checkpoint written of it"
                                                                           : "; the last good checkpoint is " +
                                                                                 last_checkpoint_.string()));
  }
}

void Guards::dilatometry_end(const dem::Engine& engine, const dem::DilatometryStage& d,
                             const dem::DilatometryResult& r) {
  const double T_lo = std::min(r.T_start_K, r.T_end_K), T_hi = std::max(r.T_start_K, r.T_end_K);
  // The ramp's temperatures are T_start + k dT (its last increment shorter): a window edge
  // within one increment of the range's ends is inside it.
  const double tol = d.dT_per_iteration_K;
  for (const dem::AlphaFitResult& f : r.fits) {
    const double lo = std::min(f.fit.from_K, f.fit.to_K), hi = std::max(f.fit.from_K, f.fit.to_K);
    const std::string window = "regression " + f.fit.key + " over [" + num(lo) + ", " + num(hi) + "] K";
    const std::string range = "the stage's temperature range [" + num(T_lo) + ", " + num(T_hi) + "] K";
    if (f.points < 2) {
      warn(engine.iteration(), "fits." + f.fit.key + ".points", static_cast<double>(f.points), 2,
           window + " holds " + std::to_string(f.points) + " point" + (f.points == 1 ? "" : "s") + " of " + range +
               " (at least 2 needed): its alpha_M (" + num(f.alpha_M.mean()) + " 1/K) is not a measurement");
      continue;
    }
    const double outside = std::max(0.0, T_lo - lo) + std::max(0.0, hi - T_hi);
    if (outside > tol)
      warn(engine.iteration(), "fits." + f.fit.key + ".outside_K", outside, tol,
           window + " reaches " + num(outside) + " K outside " + range + ": the regression covers only [" +
               num(std::max(lo, T_lo)) + ", " + num(std::min(hi, T_hi)) + "] K (" + std::to_string(f.points) +
               " points)");
  }
  const double limit = sc_.guards.residual_force_ratio;
  if (r.residual_force_ratio > limit)
    warn(engine.iteration(), "residual_force_ratio", r.residual_force_ratio, limit,
         "the relaxation ended with residual force ratio " + num(r.residual_force_ratio) + " above " +
             "guards.residual_force_ratio " + num(limit) + " (" + std::to_string(d.relax_iterations) +
             " relax_iterations): the sample is not at rest, its alpha_M is read off a moving state");
}

void Guards::stage_end(const dem::Engine& engine, const dem::TensileResult* tensile,
                       const dem::DilatometryResult* dilatometry) {
  const dem::Stage& s = sc_.stages[stage_];
  dem::StageEnd end;
  end.path = "stages[" + std::to_string(stage_) + "]." + name_;
  const std::string key = end.path + ".";
  if (std::holds_alternative<dem::DilatometryStage>(s)) end.fix = "lower " + key + "dT_per_iteration_K";
  if (std::holds_alternative<dem::TensileStage>(s)) end.fix = "lower " + key + "displacement_per_iteration_m";
  if (std::holds_alternative<dem::RelaxStage>(s)) end.fix = "raise " + key + "iterations", end.relaxed = true;
  if (std::holds_alternative<dem::ScheduleStage>(s)) end.fix = "lower " + key + "max_dT_per_iteration_K";
  if (dilatometry && dilatometry->kinetic_ratio_samples > 0) {
    end.cracking_kinetic_ratio = dilatometry->kinetic_ratio_mean;
    end.rate_control = key + "rate_control";
  }
  if (std::holds_alternative<dem::ThermalStage>(s)) end.fix = "raise " + key + "iterations_per_step";
  if (tensile) end.tensile = dem::StageEnd::Tensile{tensile->E_M_Pa, tensile->E_M_fit_Pa, tensile->nu_My, tensile->nu_Mz};
  for (const dem::MaterialCalibration& c : sc_.calibration)
    if (const auto& nu = c.nu_M)
      end.calibrated_nu = end.calibrated_nu ? std::pair{std::min(end.calibrated_nu->first, *nu),
                                                        std::max(end.calibrated_nu->second, *nu)}
                                            : std::pair{*nu, *nu};
  for (const dem::GuardWarning& w : dem::stage_end_warnings(engine, sc_.guards, end))
    warn(engine.iteration(), w.quantity, w.value, w.threshold, w.message);
}

void Guards::warn(std::uint64_t iteration, const std::string& quantity, double value, double threshold,
                  const std::string& message) {
  nlohmann::json& list = (*results_)["warnings"];
  if (!list.is_array()) list = nlohmann::json::array();
  for (const nlohmann::json& w : list)
    if (w["stage"] == stage_ && w["quantity"] == quantity) return;  // once per stage and quantity
  list.push_back({{"stage", stage_}, {"stage_type", name_}, {"iteration", iteration}, {"quantity", quantity},
                  {"value", value}, {"threshold", threshold}, {"message", message}});
  progress_.finish();
  std::fprintf(stderr, "thermodem: warning: stage %zu (%s), iteration %llu: %s\n", stage_, name_.c_str(),
               static_cast<unsigned long long>(iteration), message.c_str());
}

}  // namespace thermodem
