// The physics guards of `thermodem run`, `resume` and `branch` (libdem/probes/guards.hpp,
// thresholds: the scenario's `guards:`).
#pragma once

#include "driver/progress.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/stepper/step_guard.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace thermodem {

// Fatal faults stop the run (PhysicsFault: exit 1) and are looked for at every time-series
// interval (iterations that are multiples of output.every_iterations), after every advance of
// a schedule stage, at the end of every stage and before every checkpoint, so that no checkpoint
// and no summary holds a state that failed them. Doubtful states are warnings: a line on stderr
// and an object in the run's record (its checkpoints carry it to a resumed run), then in
// summary.json's `warnings`: {stage, stage_type, iteration, quantity, value, threshold, message}.
// A warning is recorded once per stage and quantity (the first time), so that a resumed run
// reports what the uninterrupted one does.
class Guards {
 public:
  // `scenario_warnings`: the scenario's own (dem::calibration_warnings, as the engine's factory
  // gives them, dem::ScenarioEngine::warnings).
  Guards(const dem::Scenario& sc, Progress& progress, std::vector<dem::GuardWarning> scenario_warnings);
  // The run's record, where the warnings go (its "warnings", created with the first).
  void record_in(nlohmann::json& results) { results_ = &results; }

  // Stage k (of kind `name`) starts or resumes on `engine`. The first call also records the
  // warnings of the scenario itself, as stage 0's, so that a resumed run holds them once.
  void stage(std::size_t k, const char* name, const dem::Engine& engine);
  // After an iteration of a virtual-test stage: the checks at the time-series interval.
  void after_iteration(const dem::Engine& engine) {
    if (engine.iteration() % every_ == 0) check(engine);
  }
  // After an advance of a schedule stage's stepper: the step guard (stepper/step_guard.hpp).
  void after_advance(const dem::Stepper& stepper);
  // Every check: the fatal ones, then the kinetic energy against its bound.
  void check(const dem::Engine& engine);
  // The fatal checks only (before a checkpoint is written); throws PhysicsFault naming the stage.
  void check_fatal(const dem::Engine& engine);
  void checkpoint_written(const std::filesystem::path& file) { last_checkpoint_ = file; }

  // The end of a dilatometry stage: its regression windows against the range it ran through,
  // and its relaxation.
  void dilatometry_end(const dem::Engine& engine, const dem::DilatometryStage& d, const dem::DilatometryResult& r);
  // The end of stage k, where its results are read: dem::stage_end_warnings() (quasi-staticity,
  // for a tensile test, given, its moduli and Poisson ratios; for a dilatometry, given, its K / U
  // after the first break).
  void stage_end(const dem::Engine& engine, const dem::TensileResult* tensile = nullptr,
                 const dem::DilatometryResult* dilatometry = nullptr);

 private:
  void warn(std::uint64_t iteration, const std::string& quantity, double value, double threshold,
            const std::string& message);

  const dem::Scenario& sc_;
  nlohmann::json* results_ = nullptr;
  Progress& progress_;
  std::size_t every_;
  std::size_t stage_ = 0;
  std::string name_ = "start";
  std::optional<dem::EnergyGuard> energy_;
  std::optional<dem::StepGuard> step_;  // of the schedule stage running
  std::filesystem::path last_checkpoint_;
  std::vector<dem::GuardWarning> scenario_warnings_;
  bool scenario_checked_ = false;
};

}  // namespace thermodem
