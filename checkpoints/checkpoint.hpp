// The one full-state model (DESIGN §4) and its two encodings: HDF5 files and Boost
// serialization byte buffers. Both round-trip bit-exactly.
#pragma once

#include "thermodem/core/fnv1a.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper_state.hpp"
#include "thermodem/virtual_tests/stage_state.hpp"

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

inline constexpr std::uint32_t kCheckpointFormatVersion = 8;
// The oldest format a checkpoint file may have and still read (checkpoint_fields.hpp, holds_fields_of).
inline constexpr std::uint32_t kOldestReadableCheckpointVersion = 3;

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
  std::string run_id;          // the identity of the run that wrote it (its run folder's run.json)
};

// How far a file a run appends to (timeseries.csv, history.csv) had been written when the
// checkpoint was: its length and the FNV-1a 64 of those bytes, so that a resume keeps exactly
// that prefix and can tell it is the run's own.
struct StreamPosition {
  std::uint64_t bytes = 0;
  std::uint64_t checksum = kFnvOffset;  // FNV-1a of nothing
};

// Where a run of a scenario was: the stage being run (stage.kind != none) or about to start
// (none; stage_index = the number of stages when the run is over), the driver's record of the
// run so far (JSON text: the sample's figures and the finished stages' results, so that a
// resumed run reports what the uninterrupted one would), and its output files' lengths.
struct RunPosition {
  std::uint64_t stage_index = 0;
  std::string results;
  StreamPosition timeseries, history;
};

struct Checkpoint {
  std::uint32_t format_version = kCheckpointFormatVersion;
  std::string code_version;    // THERMODEM_VERSION of the writer
  std::string scenario_text;   // the scenario YAML as run
  std::string scenario_name;
  EngineState engine;
  StepperState stepper;        // of the schedule stage being run; defaults in other stages
  StageState stage;            // the running stage's own state
  RunPosition run;
  CheckpointMeta meta;
};

// A checkpoint of a stepper's state as every writer starts it (the run's checkpointer, the FMU's
// states, the Python module, the bench): this build's version, the scenario as run, the engine
// and stepper states; the writer adds its stage, run position and /meta.
Checkpoint make_checkpoint(const Engine& engine, const StepperState& stepper, std::string scenario_text = {},
                           std::string scenario_name = {});

// HDF5 file, written to a temporary file in the same folder, flushed, fsynced and renamed.
void write_checkpoint(const Checkpoint& c, const std::filesystem::path& file);
Checkpoint read_checkpoint(const std::filesystem::path& file);

// Boost.Serialization binary archive (for in-memory FMU states). The buffer starts with a
// magic tag and the format version, and ends with a checksum, so foreign or damaged bytes
// are refused with CheckpointError.
std::vector<std::byte> serialize_checkpoint(const Checkpoint& c);
Checkpoint deserialize_checkpoint(const std::byte* data, std::size_t size);

}  // namespace dem
