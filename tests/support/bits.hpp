// Bit-for-bit comparison of result arrays, for the determinism and vector-lane tests.
#pragma once

#include <cstring>
#include <vector>

namespace dem::testing {

// True when a and b hold the same doubles bit for bit (so +0 differs from -0, and equal NaNs match).
inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace dem::testing
