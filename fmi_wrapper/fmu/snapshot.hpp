// An FMU instance's state as a value (FMU states, get/set and serialized): lifecycle,
// parameters, inputs, experiment times and, once the sample is built, the full checkpoint.
// Apart from the instance so that tools can read a serialized FMU state (fmi_wrapper/bench).
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::fmu {

// Lifecycle (FMI 2 Co-Simulation names in brackets): instantiated, initialization mode,
// step mode [stepComplete], terminated, error (after a failed step: terminate, reset, free).
enum class Mode : std::uint8_t { instantiated = 0, initialization = 1, step = 2, terminated = 3, error = 4 };
const char* mode_name(Mode m);

// The FMU's parameters. The stepper's settings (max_dT_per_iteration, relaxation, the
// relaxation tolerances and cap, boundary) are a dem::StepperSettings, starting at its
// defaults (those of a schedule stage), described in stepper/stepper_settings.hpp.
struct Parameters {
  std::string scenario = "scenario.yaml";
  std::int32_t seed = 0;
  dem::StepperSettings stepper;
  std::int32_t threads = 0;  // as the engine's and the CLI's default (Engine::set_threads)
};

struct Inputs {
  double T_K = 723.15;
  double eps[3] = {0, 0, 0};
  double T_inf_K = 293.15, h_W_per_m2_K = 0;  // thermal mode
  dem::FaceInputs faces;                      // thermal mode: each face's own over those
};

// Everything an FMU state holds: lifecycle, parameters, inputs, experiment times, and (once
// the sample is built) the full checkpoint: engine, stepper (master time, inputs, the history's
// digest: a state's size does not grow with the number of steps), scenario.
struct Snapshot {
  Mode mode = Mode::instantiated;
  Parameters parameters;
  Inputs inputs;
  double start_time_s = 0;
  bool stop_defined = false;
  double stop_time_s = 0;
  std::optional<dem::Checkpoint> checkpoint;
};

// Serialized FMU state: magic tag, format version, the snapshot's own fields, the checkpoint
// as serialize_checkpoint() encodes it, and a checksum of everything before it.
inline constexpr std::uint32_t kStateFormatVersion = 4;  // a reader accepts this version only
std::vector<std::byte> serialize_snapshot(const Snapshot& s);
// Throws std::runtime_error naming what is wrong for foreign, truncated or damaged bytes (a
// state cut short is told from a damaged one: its fields or checkpoint run past the end).
Snapshot deserialize_snapshot(const std::byte* data, std::size_t size);
// True when `data` starts with a serialized FMU state's tag (whatever follows): `size` bytes,
// of which the first min(size, 16) are read.
bool has_fmu_state_tag(const std::byte* data, std::size_t size);
inline constexpr std::size_t kFmuStateTagSize = 16;

}  // namespace thermodem::fmu
