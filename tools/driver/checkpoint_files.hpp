// The checkpoint files of a run folder: DIR/checkpoints/<iteration>.h5 and final.h5.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"

#include <cstdint>
#include <filesystem>
#include <map>

namespace thermodem {

// The numbered checkpoints <iteration>.h5 of a folder, by iteration (other files ignored,
// among them the temporary files of an interrupted write).
std::map<std::uint64_t, std::filesystem::path> numbered_checkpoints(const std::filesystem::path& folder);

struct FoundCheckpoint {
  std::filesystem::path file;
  dem::Checkpoint checkpoint;
};

// `path` is a checkpoint file (read as is), or a run folder or its checkpoints/ folder: then
// the newest checkpoint of the folder's run (run.json's run id) that reads back complete
// (highest iteration; final.h5 wins a tie), skipping unreadable ones and other runs' with a
// warning on stderr. Throws CheckpointError when there is none.
FoundCheckpoint find_checkpoint(const std::filesystem::path& path);

}  // namespace thermodem
