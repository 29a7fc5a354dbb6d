#include "thermodem/setup/stepper_factory.hpp"

#include <stdexcept>
#include <utility>
#include <variant>

namespace dem {
namespace {

EngineSettings engine_settings(const Scenario& sc, int threads) {
  EngineSettings s;
  s.integrator.scheme = sc.integrator.scheme;
  s.integrator.phi = sc.integrator.phi;
  s.integrator.local_damping = sc.integrator.local_damping;
  s.integrator.time_step_s = sc.integrator.time_step_s.value_or(0.0);
  s.safety_factor_k = sc.integrator.safety_factor_k;
  s.reference_temperature_K = sc.initial_temperature_K;
  s.threads = threads >= 0 ? threads : sc.threads;
  s.interface_bonds = sc.interface_bonds;
  s.failure_rule = sc.failure_rule;
  s.nonlocal_radius_m = sc.nonlocal_radius_m;
  return s;
}

// The materials by phase: matrix, then the inclusion if any.
std::vector<Material> materials_of(const Scenario& sc) {
  std::vector<Material> m{sc.matrix};
  if (sc.inclusion) m.push_back(*sc.inclusion);
  return m;
}

Engine make_engine(const Scenario& sc, const SampleGeometry& g, int threads) {
  try {
    return Engine(g, materials_of(sc), engine_settings(sc, threads));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(origin_of(sc) + ": integrator: " + e.what());
  }
}

}  // namespace

ScenarioEngine engine_from_scenario(const Scenario& sc, int threads, const BuildProgress& progress,
                                    SampleCache* cache) {
  SampleStats stats;
  std::optional<InclusionReport> inclusions;
  std::optional<NotchReport> notch;
  const SampleGeometry g = make_sample(sc, stats, &inclusions, progress, &notch, threads, cache);
  return {make_engine(sc, g, threads), stats, std::move(inclusions), notch, calibration_warnings(sc)};
}

ScenarioRecord record_of(const Scenario& sc) {
  std::error_code ec;
  return {sc.text, sc.name,
          sc.file.empty() ? std::filesystem::current_path(ec) : std::filesystem::absolute(sc.file, ec).parent_path()};
}

GuardSettings guards_of(const ScenarioRecord& r, std::string* why) {
  try {
    return parse_scenario(r.text, r.name, r.directory).guards;
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return GuardSettings{};
  }
}

StepperSettings schedule_settings(const Scenario& sc) {
  for (const Stage& st : sc.stages)
    if (const auto* schedule = std::get_if<ScheduleStage>(&st)) return schedule->stepper;
  return ScheduleStage{}.stepper;
}

ScenarioStepper stepper_from_scenario(const Scenario& sc, const StepperSettings& settings, int threads) {
  ScenarioEngine built = engine_from_scenario(sc, threads);
  StepperSettings s = settings;
  s.thermal = sc.stepper_thermal;
  try {
    return {Stepper(std::move(built.engine), s), record_of(sc), sc.guards, 0, {}, std::move(built.warnings)};
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(origin_of(sc) + ": " + e.what());
  }
}

ScenarioStepper stepper_from_checkpoint(Checkpoint c, int threads, const std::filesystem::path& fallback) {
  ScenarioRecord record{std::move(c.scenario_text), std::move(c.scenario_name),
                        c.meta.scenario_directory.empty() ? fallback : std::filesystem::path(c.meta.scenario_directory)};
  std::string why;
  const GuardSettings guards = guards_of(record, &why);
  return {Stepper(Engine(std::move(c.engine), threads), std::move(c.stepper)), std::move(record), guards,
          c.run.stage_index, why, {}};
}

Checkpoint checkpoint_of(const Stepper& stepper, const ScenarioRecord& r, std::uint64_t stage_index) {
  Checkpoint c = make_checkpoint(stepper.engine(), stepper.state(), r.text, r.name);
  // Between stages (no stage state): `thermodem resume` starts the stage it was opened at afresh
  // from this state.
  c.run.stage_index = stage_index;
  c.meta.scenario_directory = r.directory.string();
  return c;
}

}  // namespace dem
