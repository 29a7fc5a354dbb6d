// For tests only: writes deliberately defective checkpoint files.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"

#include <filesystem>
#include <string>

namespace dem::detail {

struct CheckpointDefects {
  std::uint32_t format_version = kCheckpointFormatVersion;  // claimed in /format_version
  std::string format = "thermodem-checkpoint";              // claimed in /format
  std::string omit_path;     // leaves out this object and everything below it ("/bonds/l0")
  bool check_sizes = true;   // false: writes columns of inconsistent lengths as given
};

// Writes `c` to `file` directly (not atomic) with the given defects.
void write_checkpoint_for_test(const Checkpoint& c, const std::filesystem::path& file,
                               const CheckpointDefects& defects);

}  // namespace dem::detail
