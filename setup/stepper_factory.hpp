// The one way from a scenario or a checkpoint to a running engine and stepper: every front end
// (the driver's stages and sweeps, the FMU, the Python module, the cosim study) builds its
// engine here, so a new scenario input reaches them all at once.
//
// DESIGN §2 draws these as Stepper::from_scenario / from_checkpoint / serialize. They are free
// functions of setup/ instead: the stepper sits in the engine, below the scenario reader and
// the file encodings, and a static member would make the engine depend on YAML and HDF5. A
// checkpoint is one value (checkpoints/checkpoint.hpp) with two encodings, so from_checkpoint
// takes the value and serialize is checkpoint_of() then serialize_checkpoint() or
// write_checkpoint().
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/scenario_setup.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dem {

// An engine built from a scenario, what building its sample reported, and the scenario's own
// physics warnings (calibration_warnings), for the front end to report as its guards' warnings.
struct ScenarioEngine {
  Engine engine;
  SampleStats stats;
  std::optional<InclusionReport> inclusions;  // sample.inclusions, if any
  std::optional<NotchReport> notch;           // sample.notch, if any
  std::vector<GuardWarning> warnings;
};

// The scenario's sample built (with `progress`, may be empty) or loaded, its inclusions placed
// and notch cut (make_sample), and the engine over it with the scenario's materials and engine
// settings; `threads` >= 0 overrides the scenario's thread count, the packing's and the engine's;
// a `cache` of a folder: the sample built through it (make_sample). Throws SampleFileError, or
// ScenarioError naming the scenario for a sample or integrator setting the engine refuses.
ScenarioEngine engine_from_scenario(const Scenario& scenario, int threads, const BuildProgress& progress = {},
                                    SampleCache* cache = nullptr);

// What a stepper's checkpoints carry besides its state: the scenario it was built from.
struct ScenarioRecord {
  std::string text, name;
  std::filesystem::path directory;  // where its relative paths resolve
};
// The record of a scenario: its text and name, and its file's folder (the current folder for a
// scenario from a string).
ScenarioRecord record_of(const Scenario& scenario);
// The guards' thresholds of a recorded scenario (`guards:`), or the defaults when its text does
// not read here (a material file it names is not on this machine: a checkpoint holds the whole
// sample); then `why`, when given, says why.
GuardSettings guards_of(const ScenarioRecord& scenario, std::string* why = nullptr);

// A stepper and what goes with it: its scenario, the guards' thresholds and the stage of the
// run it belongs to (a checkpoint's; 0 for a stepper opened on a scenario).
struct ScenarioStepper {
  Stepper stepper;
  ScenarioRecord scenario;
  GuardSettings guards;
  std::uint64_t stage_index = 0;
  std::string guards_note;  // from a checkpoint whose scenario does not read here: why (guards_of)
  // The scenario's own physics warnings (ScenarioEngine::warnings); none from a checkpoint
  // (they were reported where it was built).
  std::vector<GuardWarning> warnings;
};

// The stepper settings a scenario steps with: those of its first schedule stage, else the
// defaults.
StepperSettings schedule_settings(const Scenario& scenario);

// A new stepper over engine_from_scenario(scenario, threads) with `settings` (the strain
// reference: the sample as built) in the scenario's mode (`stepper.thermal`, which replaces
// settings.thermal). Throws ScenarioError naming the scenario for a mode the stepper refuses.
ScenarioStepper stepper_from_scenario(const Scenario& scenario, const StepperSettings& settings, int threads);

// A stepper restored from a checkpoint (read from a file or from bytes); `threads` > 0
// overrides its thread count. Its scenario resolves in the checkpoint's
// /meta/scenario_directory, else in `fallback`.
ScenarioStepper stepper_from_checkpoint(Checkpoint checkpoint, int threads,
                                        const std::filesystem::path& fallback = {});

// The checkpoint of a stepper (serialize: serialize_checkpoint() or write_checkpoint() of it).
Checkpoint checkpoint_of(const Stepper& stepper, const ScenarioRecord& scenario, std::uint64_t stage_index = 0);

}  // namespace dem
