// The one full-state model (DESIGN §4) and its two encodings: HDF5 files and Boost
// serialization byte buffers. Both round-trip bit-exactly.
#pragma once

#include "engine/engine.hpp"
#include "stepper/stepper_state.hpp"

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

inline constexpr std::uint32_t kCheckpointFormatVersion = 2;

// A checkpoint that cannot be read: missing, not HDF5, truncated, corrupted, incomplete, or
// of another format version. The message names the file (or "buffer") and what is wrong.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Values that may differ between two runs of the same state; written to /meta only.
struct CheckpointMeta {
  std::string created_utc;     // ISO 8601
  std::string host;
  std::string run_directory;
  double wall_seconds = 0;     // of the run so far
  std::string scenario_directory;  // resolves the scenario's relative paths on resume
};

// Where a `thermodem run` was when the checkpoint was written: the index of the scenario
// stage being run (a schedule stage) and the schedule's master time reached in it.
struct RunPosition {
  std::uint64_t stage_index = 0;
  double stage_time_s = 0;     // master time of the schedule [s]
};

struct Checkpoint {
  std::uint32_t format_version = kCheckpointFormatVersion;
  std::string code_version;    // THERMODEM_VERSION of the writer
  std::string scenario_text;   // the scenario YAML as run
  std::string scenario_name;
  EngineState engine;
  StepperState stepper;
  RunPosition run;
  CheckpointMeta meta;
};

// HDF5 file, written to a temporary file in the same folder, flushed, fsynced and renamed.
void write_checkpoint(const Checkpoint& c, const std::filesystem::path& file);
Checkpoint read_checkpoint(const std::filesystem::path& file);

// Boost.Serialization binary archive (for in-memory FMU states). The buffer starts with a
// magic tag and the format version, and ends with a checksum, so foreign or damaged bytes
// are refused with CheckpointError.
std::vector<std::byte> serialize_checkpoint(const Checkpoint& c);
Checkpoint deserialize_checkpoint(const std::byte* data, std::size_t size);

}  // namespace dem
