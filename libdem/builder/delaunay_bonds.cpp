// Delaunay bond network.
//
// Dropping rule. The raw Delaunay triangulation of the packed sample has a coordination
// of about 14.5 in the bulk. Its convex hull, though, is covered with flat tetrahedra
// (slivers) whose edges join elements of the outer layer far apart along the face, across
// gaps where another element could sit: such an edge is no cohesive contact. An edge (i, j)
// is therefore dropped when the gap between the two surfaces is larger than the mean
// diameter of the pair:
//     g_ij = d_ij - r_i - r_j  >  max_gap_ratio * (r_i + r_j) / 2,   max_gap_ratio = 2,
// i.e. d_ij > 2 (r_i + r_j). No bulk edge is that long (bulk gaps stay below ~1.5 mean
// radii): the rule removes only hull-sliver edges of the boundary layer (4 % of the edges
// at 10,000 elements, 1 % at 1,000,000), and the bulk coordination stays the Delaunay one.
// Being purely radial and the same on the six faces, the rule leaves the fabric isotropic
// (eigenvalues 1/3 +- 0.001). Smaller ratios would start cutting bulk edges, i.e. an
// arbitrary part of the second neighbour shell. Since only the boundary layer is affected,
// the coordination depends on the sample size through the faces' share: on the periodic
// packing cut along the faces (the default), 13.31 at 2,000 elements, 13.79 at 10,000 (the
// paper reports 13.6 for its 10,000), 14.19 at 100,000 and 14.37 at 1,000,000, while the
// elements more than 3 mean radii from every face have 14.51-14.52 at every size from 10,000
// to 1,000,000 (14.53-14.60 over three seeds at 2,000).
// As a safeguard against weakly connected elements, a dropped edge is restored when one of
// its ends would otherwise keep fewer than min_bonds (4) bonds, by increasing gap; these
// are counted in restored_edges (none in practice: none restored at 2,000, 10,000 and
// 1,000,000 elements, whose fewest bonds per element are 6, 5 and 4).
#include "thermodem/builder/delaunay_bonds.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <numeric>
#include <utility>

namespace dem::builder {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<Index, Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, Tds>;

// Sorts by (i, j).
bool pair_less(const BondPair& a, const BondPair& b) {
  return a.i != b.i ? a.i < b.i : a.j < b.j;
}

}  // namespace

// Builds the triangulation (CGAL spatially sorts the input) and lists its finite edges.
// The Delaunay triangulation is unique (CGAL resolves degeneracies by a symbolic
// perturbation that depends on the points only), so the edge set is deterministic.
std::vector<BondPair> delaunay_edges(const std::vector<Vec3>& points) {
  std::vector<std::pair<Delaunay::Point, Index>> input;
  input.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    input.emplace_back(Delaunay::Point(points[k][0], points[k][1], points[k][2]),
                       static_cast<Index>(k));
  const Delaunay dt(input.begin(), input.end());
  std::vector<BondPair> edges;
  edges.reserve(dt.number_of_finite_edges());
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const Index a = e->first->vertex(e->second)->info();
    const Index b = e->first->vertex(e->third)->info();
    edges.push_back(BondPair{std::min(a, b), std::max(a, b)});
  }
  std::sort(edges.begin(), edges.end(), pair_less);
  return edges;
}

// Applies the gap rule, then restores the shortest dropped edges of under-connected elements.
BondSelection select_bonds(const std::vector<Vec3>& pos, const std::vector<double>& rad,
                           const BondRule& rule) {
  BondSelection sel;
  const std::vector<BondPair> edges = delaunay_edges(pos);
  sel.delaunay_edges = edges.size();
  std::vector<double> gap_ratio(edges.size());
  std::vector<char> keep(edges.size());
  std::vector<std::size_t> degree(pos.size(), 0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const Index i = edges[e].i, j = edges[e].j;
    const double sum = rad[i] + rad[j];
    gap_ratio[e] = ((pos[i] - pos[j]).norm() - sum) / (0.5 * sum);
    keep[e] = gap_ratio[e] <= rule.max_gap_ratio;
    if (keep[e]) {
      ++degree[i];
      ++degree[j];
    }
  }
  // Dropped edges by increasing gap (ties by edge order); restore while an end lacks bonds.
  std::vector<std::size_t> dropped;
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (!keep[e]) dropped.push_back(e);
  std::stable_sort(dropped.begin(), dropped.end(),
                   [&](std::size_t a, std::size_t b) { return gap_ratio[a] < gap_ratio[b]; });
  for (const std::size_t e : dropped) {
    const Index i = edges[e].i, j = edges[e].j;
    if (degree[i] < rule.min_bonds || degree[j] < rule.min_bonds) {
      keep[e] = 1;
      ++degree[i];
      ++degree[j];
      ++sel.restored_edges;
    }
  }
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (keep[e]) sel.bonds.push_back(edges[e]);
  sel.dropped_edges = edges.size() - sel.bonds.size();
  return sel;
}

}  // namespace dem::builder
