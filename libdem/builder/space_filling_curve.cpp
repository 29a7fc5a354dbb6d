// 3D Hilbert curve after J. Skilling, "Programming the Hilbert curve", AIP Conf. Proc. 707
// (2004): coordinates are turned into the "transposed" Hilbert index in place, whose bits,
// interleaved from the most significant one, give the position along the curve.
#include "thermodem/builder/space_filling_curve.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace dem {

// Skilling's AxestoTranspose for n = 3, then bit interleaving into one integer key.
std::uint64_t hilbert_key(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  if (bits < 1 || bits > kHilbertBits) throw std::invalid_argument("hilbert_key: bits");
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t M = 1u << (bits - 1);
  // Inverse undo of the excess work.
  for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
    const std::uint32_t P = Q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & Q) {
        X[0] ^= P;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & P;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  // Gray encode.
  for (int i = 1; i < 3; ++i) X[i] ^= X[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t Q = M; Q > 1; Q >>= 1)
    if (X[2] & Q) t ^= Q - 1;
  for (int i = 0; i < 3; ++i) X[i] ^= t;
  // Interleave: the most significant bit of X[0], then of X[1], of X[2], then the next bits.
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < 3; ++i) key = (key << 1) | ((X[i] >> b) & 1u);
  return key;
}

// Quantises each coordinate to [0, 2^21 - 1] over the box and returns the Hilbert keys.
std::vector<std::uint64_t> hilbert_keys(const std::vector<Vec3>& points, const Vec3& lo,
                                        const Vec3& hi) {
  const double cells = static_cast<double>(1u << kHilbertBits);
  const std::uint32_t top = (1u << kHilbertBits) - 1;
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::uint32_t q[3];
    for (int a = 0; a < 3; ++a) {
      const double span = hi[a] - lo[a];
      const double u = span > 0 ? (points[k][a] - lo[a]) / span * cells : 0.0;
      q[a] = u <= 0 ? 0u : (u >= top ? top : static_cast<std::uint32_t>(std::floor(u)));
    }
    keys[k] = hilbert_key(q[0], q[1], q[2]);
  }
  return keys;
}

// Sorts the indices by (key, old index).
std::vector<Index> hilbert_order(const std::vector<Vec3>& points, const Vec3& lo,
                                 const Vec3& hi) {
  const std::vector<std::uint64_t> keys = hilbert_keys(points, lo, hi);
  std::vector<Index> order(points.size());
  std::iota(order.begin(), order.end(), Index{0});
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  return order;
}

}  // namespace dem
