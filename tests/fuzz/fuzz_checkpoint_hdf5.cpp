// Fuzz target: the HDF5 checkpoint reader (checkpoints/checkpoint_hdf5_read.cpp), as
// `thermodem resume`, `branch`, `inspect` and `replay` read a checkpoint file; an accepted
// checkpoint is then used as resume uses it (checkpoint_use.hpp). HDF5 itself (Debian's
// libhdf5) is not instrumented: coverage guides through this project's reader only, and a
// fault inside libhdf5 shows only if it crashes.
#include "checkpoint_use.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static thermodem::fuzz::ScratchFile file("checkpoint.h5");
  try {
    thermodem::fuzz::use_checkpoint(dem::read_checkpoint(file.write(data, size)));
  } catch (const dem::CheckpointError&) {
  }
  return 0;
}
