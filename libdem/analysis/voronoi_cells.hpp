// The Voronoi tessellation of the element centres, clipped to the sample's box, and each bond's
// facet: the face its two elements' cells share (ARCHITECTURE.md, "Crack surface").
//
// The bonds are edges of the Delaunay triangulation of the centres (builder/delaunay_bonds.cpp:
// CGAL's Delaunay_triangulation_3, unweighted), so the tessellation dual to them is the Voronoi
// diagram of the centres, not the Laguerre (power) diagram, whose dual is the regular
// triangulation of the centres weighted by their radii. Each cell is computed alone, as voro++
// does: the box, clipped by the bisector plane of every neighbour that can reach it (by
// increasing distance, until the nearest remaining one is further than twice the cell's
// farthest vertex). Cells clipped so tile the box.
#pragma once

#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/thread_team.hpp"
#include "thermodem/core/types.hpp"

#include <array>
#include <limits>
#include <memory>
#include <vector>

namespace dem {

// The neighbour of a face that lies on the box.
inline constexpr Index kBoxFace = std::numeric_limits<Index>::max();

struct VoronoiFace {
  Index neighbour = kBoxFace;  // the element across the face, or kBoxFace
  double area_m2 = 0;
  int box_face = -1;           // with kBoxFace: which box face it lies on (dem::Face), else -1
};

struct VoronoiCell {
  std::vector<VoronoiFace> faces;  // nonzero-area faces, in the order they were cut
  double volume_m3 = 0;            // of the polyhedron (tetrahedra from its vertex centroid)
};

// The centres, the box [lo, hi] and a cell list over them, for computing cells one at a time.
class VoronoiTessellation {
 public:
  VoronoiTessellation(std::vector<Vec3> centres, const Vec3& lo, const Vec3& hi);
  ~VoronoiTessellation();
  VoronoiTessellation(const VoronoiTessellation&) = delete;
  VoronoiTessellation& operator=(const VoronoiTessellation&) = delete;

  // Cell e clipped to the box (no faces when its centre lies outside the box).
  VoronoiCell cell(Index e) const;
  std::size_t size() const { return centres_.size(); }

  struct Search;  // the cell list (defined in the .cpp)

 private:
  std::vector<Vec3> centres_;
  Vec3 lo_, hi_;
  std::unique_ptr<Search> search_;
};

// One element's share of a box face: the face of its cell that lies on it.
struct BoxFaceShare {
  Index element = 0;
  double area_m2 = 0;
};

// What the cells of the tessellation of the reference positions (the centres at bonding),
// clipped to [lo, hi], give the engine and the conduction, from one computation of each cell:
struct VoronoiMeasures {
  // each bond's facet area [m^2]: the face between its ends' cells, read from the cell of its i
  // end; 0 where the cells do not touch inside the box (BondGeometry::facet_area);
  std::vector<double> facet_area;
  // for each box face (dem::Face), the elements whose cell has a face on it and that face's
  // area, by increasing element: the shares tile the box face, so they add up to its area.
  std::array<std::vector<BoxFaceShare>, kFaceCount> box_face;
};

// Every cell is computed once and alone, so the result does not depend on `threads` (members of
// `team`).
VoronoiMeasures voronoi_measures(const Vec3Array& reference_position, const Vec3& lo, const Vec3& hi,
                                 const BondState& bonds, const Adjacency& adjacency, ThreadTeam& team, int threads);

}  // namespace dem
