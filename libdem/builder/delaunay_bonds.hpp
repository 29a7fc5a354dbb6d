// Bond network from a 3D Delaunay triangulation of the element centres (paper section 4.3,
// step 3). delaunay_bonds.cpp is the only file of the engine that includes CGAL.
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <cstddef>
#include <vector>

namespace dem::builder {

// All finite edges of the Delaunay triangulation of the points, as pairs i < j sorted by (i, j).
std::vector<BondPair> delaunay_edges(const std::vector<Vec3>& points);

// Edge-dropping rule (see the comment at the top of delaunay_bonds.cpp).
struct BondRule {
  double max_gap_ratio = 2.0;   // drop an edge when d - r_i - r_j > max_gap_ratio (r_i + r_j)/2,
                                // i.e. by default when d_ij > 2 (r_i + r_j)
  std::size_t min_bonds = 4;    // ...unless one of its ends would keep fewer bonds than this
};

struct BondSelection {
  std::vector<BondPair> bonds;  // kept edges, i < j, sorted by (i, j)
  std::size_t delaunay_edges = 0;
  std::size_t dropped_edges = 0;
  std::size_t restored_edges = 0;  // dropped by the gap rule but kept for min_bonds
};

// Delaunay edges of the centres, filtered by the rule.
BondSelection select_bonds(const std::vector<Vec3>& pos, const std::vector<double>& rad,
                           const BondRule& rule = {});

}  // namespace dem::builder
