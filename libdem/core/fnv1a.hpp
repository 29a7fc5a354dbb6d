// FNV-1a, 64 bit (Fowler, Noll, Vo): the one checksum of the project's stored data (checkpoint
// datasets and buffers, the stepper's history digest, a run's output streams). Not
// cryptographic: it detects damage and mix-ups, not tampering.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dem {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ull;

// Continues the checksum `h` over n bytes at `data` (h = kFnvOffset starts one).
inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace dem
