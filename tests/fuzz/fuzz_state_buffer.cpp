// Fuzz target: the checkpoint state buffer reader (dem::deserialize_checkpoint,
// checkpoints/checkpoint_boost.cpp: the Boost.Serialization archive inside the FMU state and
// `resume --via-buffer`). Each input is read twice: as it is, and with its header's length
// and its trailing FNV-1a checksum made right, so that mutations reach the archive behind the
// checksum instead of stopping at it. An accepted checkpoint is then used as resume uses it.
#include "checkpoint_use.hpp"
#include "fuzz_support.hpp"

#include "thermodem/checkpoints/checkpoint_fields.hpp"

#include <cstring>
#include <vector>

namespace {

void read(const std::byte* data, std::size_t size) {
  try {
    thermodem::fuzz::use_checkpoint(dem::deserialize_checkpoint(data, size));
  } catch (const dem::CheckpointError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  read(reinterpret_cast<const std::byte*>(data), size);
  // The layout of FORMAT.md, "Checkpoint state buffer": 8-byte tag, uint32 version, uint64
  // payload length, the payload, uint64 FNV-1a of everything before it (little-endian).
  constexpr std::size_t kLengthAt = 12, kHeader = 20, kChecksum = 8;
  if (size < kHeader + kChecksum) return 0;
  std::vector<std::byte> fixed(reinterpret_cast<const std::byte*>(data), reinterpret_cast<const std::byte*>(data) + size);
  const std::uint64_t length = size - kHeader - kChecksum;
  std::memcpy(&fixed[kLengthAt], &length, sizeof length);
  const std::uint64_t sum = dem::checkpoint_fields::fnv1a(fixed.data(), size - kChecksum);
  std::memcpy(&fixed[size - kChecksum], &sum, sizeof sum);
  if (std::memcmp(fixed.data(), data, size) != 0) read(fixed.data(), size);
  return 0;
}
