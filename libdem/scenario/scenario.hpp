// Validated scenario: what the YAML file says, as spec structs. Read by the CLI and the FMU;
// the engine itself never sees YAML. All numbers are SI; a key names its unit.
#pragma once

#include "thermodem/analysis/bounds.hpp"
#include "thermodem/builder/inclusions.hpp"
#include "thermodem/builder/notch.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/core/material.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/integrator/integrator.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/virtual_tests/stages.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace dem {

// Thrown for any invalid scenario: the message names the file, the key and what was expected.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct IntegratorSpec {
  Scheme scheme = Scheme::velocity_verlet;
  double phi = 1.0;                     // Tchamwa-Wielgosz parameter, >= 1
  double safety_factor_k = 6.283185307179586;  // eq. (10): dt = min(t_os) / k, k >= 2 pi
  std::optional<double> time_step_s;    // requested time step; default: the critical one
  // Cundall's non-viscous local damping in [0, 1). 0.3, not the engine's 0 (IntegratorSettings):
  // a scenario is a quasi-static test, and undamped its results are read off a ringing sample
  // (docs/reliability.md, "Physics guards").
  double local_damping = 0.3;
};

// Sample: built from a packing spec, or loaded from a sample file.
struct SampleSpec {
  std::optional<PackingSpec> build;
  std::optional<std::filesystem::path> load;  // resolved relative to the scenario file
  // Random spherical inclusions placed after building or loading (paper section 6);
  // `sample.inclusions` in the YAML. Needs materials.inclusion when it places any.
  std::optional<InclusionSpec> inclusions;
  // A straight pre-cut notch (builder/notch.hpp), cut after the inclusions; `sample.notch`.
  std::optional<NotchSpec> notch;
};

using Stage = std::variant<DilatometryStage, TensileStage, RelaxStage, ScheduleStage, ThermalStage>;

// Macroscopic phase properties (Table 1) for the Hashin-Shtrikman bounds and Selsing's
// pressure reported beside the results.
struct ReferencePhases {
  IsotropicPhase matrix, inclusion;
};

struct OutputSpec {
  std::size_t every_iterations = 100;  // time-series sampling period
  std::size_t snapshots_every_iterations = 0;  // ParaView snapshots (0: none)
};

// What a phase's material file (`materials.<phase>.file`) records of its calibration (its
// `calibration:` map): the physics guards' references. All empty for a phase given by its own
// keys, or a file without a `calibration:` map (hand-set values).
struct MaterialCalibration {
  std::filesystem::path file;  // the material file read (empty: none)
  // `calibration.targets.nu_M`, unless the scenario overrides a key that sets nu_M (E_mu_Pa,
  // R_mu, nu_mu).
  std::optional<double> nu_M;
  // The failure rule the file's sigma_f_mu_Pa is calibrated under: `calibration.failure_rule`,
  // the paper's where the record names none; none where the scenario overrides sigma_f_mu_Pa.
  std::optional<FailureRule> failure_rule;
};

struct Scenario {
  std::string name;
  std::filesystem::path file;           // where it was read from (empty for a string)
  std::string text;                     // the YAML text as read
  std::uint64_t seed = 1;
  int threads = 0;                      // 0: OpenMP default
  SampleSpec sample;
  Material matrix;                      // phase 0
  std::optional<Material> inclusion;    // phase 1
  InterfaceBonds interface_bonds = InterfaceBonds::series;  // materials.interface_bonds
  FailureRule failure_rule = FailureRule::paper;            // failure.rule
  double nonlocal_radius_m = 0;                             // failure.nonlocal_radius_m
  IntegratorSpec integrator;
  double initial_temperature_K = 293.15;
  std::vector<Stage> stages;
  OutputSpec output;
  GuardSettings guards;                 // `guards:` (probes/guards.hpp)
  ThermalStepping stepper_thermal;      // `stepper.thermal`: the FMU's and Python's stepper's mode
  // The phases' calibration records (matrix, inclusion): the physics guards' references for a
  // tensile test's nu_M and for the failure rule (calibration_warnings()).
  MaterialCalibration calibration[2];
  std::optional<ReferencePhases> reference;
};

// Reads and validates a scenario file, after applying KEY=VALUE overrides (overrides.hpp).
// Throws ScenarioError.
Scenario read_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});
// Same from YAML text; `origin` names it in messages, `base_dir` resolves relative paths;
// `overrides`: the KEY=VALUE assignments applied to the text (apply_overrides), quoted by the
// errors about their keys instead of the re-emitted text's line numbers.
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin,
                        const std::filesystem::path& base_dir, const std::vector<std::string>& overrides = {});

// A calibrated material file on its own (scenarios/materials/*.yaml: a `material:` map and
// its `calibration:` record), validated as a scenario's `file:` material is. Throws
// ScenarioError naming the file and the key.
Material read_material_file(const std::filesystem::path& file);
// The failure rule a material file's sigma_f_mu_Pa is calibrated for: its
// `calibration.failure_rule`, the paper's where the file does not name one. Throws
// ScenarioError naming the file and the key for a value that is not a rule.
FailureRule read_calibrated_failure_rule(const std::filesystem::path& file);

// The physics guards' warnings of the scenario itself, before it runs: each phase that can
// break (finite sigma_f_mu_Pa) whose material file's sigma_f_mu_Pa is calibrated under another
// failure rule than failure.rule (MaterialCalibration::failure_rule), whose sigma_M_f then
// misses the file's target. Quantity "materials.<phase>.calibration.failure_rule"; value and
// threshold: the file's rule and the scenario's, as FailureRule values. The message names the
// file, the key, both rules and the remedies, with the material files beside it calibrated
// under the scenario's rule for the same material and search_elements.
std::vector<GuardWarning> calibration_warnings(const Scenario& scenario);

// A thermal schedule on its own (thermodem branch): a CSV file (`time [s],T [K]` header) or a
// YAML file with a `schedule:` map (the keys of a scenario's schedule stage). Throws
// ScenarioError naming the file and the line or key.
ScheduleStage read_schedule_file(const std::filesystem::path& file);
// The scenario text with its stage list replaced by one schedule stage (points written out),
// so that a branched run's checkpoints carry a scenario that resumes. Throws ScenarioError.
std::string scenario_with_schedule(const std::string& yaml_text, const ScheduleStage& schedule,
                                   const std::string& origin);

}  // namespace dem
