#include "thermodem/core/bond_store.hpp"

#include <algorithm>

namespace dem {

// Counting sort of bond ends per element; bonds are visited in index order, so each
// element's entries come out sorted by bond index.
Adjacency Adjacency::build(std::size_t elements, const std::vector<Index>& i,
                           const std::vector<Index>& j) {
  Adjacency a;
  a.offset.assign(elements + 1, 0);
  for (std::size_t b = 0; b < i.size(); ++b) {
    ++a.offset[i[b] + 1];
    ++a.offset[j[b] + 1];
  }
  for (std::size_t e = 0; e < elements; ++e) a.offset[e + 1] += a.offset[e];
  a.entry.resize(a.offset[elements]);
  std::vector<std::uint32_t> fill(a.offset.begin(), a.offset.end() - 1);
  for (std::size_t b = 0; b < i.size(); ++b) {
    a.entry[fill[i[b]]++] = static_cast<std::uint32_t>(b << 1);
    a.entry[fill[j[b]]++] = static_cast<std::uint32_t>((b << 1) | 1u);
  }
  if (std::is_sorted(i.begin(), i.end())) {
    a.first_bond.assign(elements + 1, 0);
    for (std::size_t b = 0; b < i.size(); ++b) ++a.first_bond[i[b] + 1];
    for (std::size_t e = 0; e < elements; ++e) a.first_bond[e + 1] += a.first_bond[e];
  }
  return a;
}

}  // namespace dem
