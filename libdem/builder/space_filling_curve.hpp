// 3D Hilbert space-filling curve, used to renumber elements so that elements close in
// space are close in memory (bond ends close in index, cache-friendly sweeps).
#pragma once

#include "thermodem/core/types.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// Bits per axis of the quantisation grid used by hilbert_keys (3 x 21 = 63-bit keys).
inline constexpr int kHilbertBits = 21;

// Hilbert index of integer grid coordinates (each < 2^bits, 1 <= bits <= 21).
std::uint64_t hilbert_key(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                          int bits = kHilbertBits);

// Hilbert keys of points quantised on a 2^21-per-axis grid spanning the box [lo, hi].
std::vector<std::uint64_t> hilbert_keys(const std::vector<Vec3>& points, const Vec3& lo,
                                        const Vec3& hi);

// Permutation sorting points along the Hilbert curve: order[new_index] = old_index.
// Ties (same key) keep the old relative order, so the result is fully deterministic.
std::vector<Index> hilbert_order(const std::vector<Vec3>& points, const Vec3& lo,
                                 const Vec3& hi);

}  // namespace dem
