// Writes the checkpoint state buffer (dem::serialize_checkpoint) of a checkpoint file: a seed
// of the state_buffer fuzz target. Usage: fuzz_seed_state_buffer CHECKPOINT.h5 OUT
#include "thermodem/checkpoints/checkpoint.hpp"

#include <cstdio>
#include <fstream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CHECKPOINT.h5 OUT\n", argv[0]);
    return 2;
  }
  try {
    const std::vector<std::byte> b = dem::serialize_checkpoint(dem::read_checkpoint(argv[1]));
    std::ofstream out(argv[2], std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    if (!out.flush()) {
      std::fprintf(stderr, "%s: cannot write\n", argv[2]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
