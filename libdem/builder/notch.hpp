// A straight pre-cut notch in a sample (`sample.notch`): the bonds crossing a half-plane are
// removed before the engine is built, as a saw cut. The half-plane lies in the plane
// x_normal = position_m and reaches depth_m into the sample from one face across it (a single
// edge notch; with normal x it is a mode-I crack for the tensile test along x).
//
// A bond crosses the notch when the segment between its two centres meets the half-plane: its
// ends lie strictly on opposite sides of the plane, and the point where the segment passes the
// plane lies less than depth_m from the face. A removed bond carries nothing, as a broken one
// does (failure/failure.hpp: no contact, no closure), so the engine's broken_bonds and
// crack_area_density count only what breaks under load; the cut is reported apart
// (NotchReport: its bonds and their facet areas).
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <cstddef>

namespace dem {

struct NotchSpec {
  int normal_axis = 0;          // the plane's normal: 0 x, 1 y, 2 z
  double position_m = 0;        // the plane's coordinate along the normal [m]
  Face face = Face::y_minus;    // the face the notch is cut from (its axis is not the normal)
  double depth_m = 0;           // how far the notch reaches from that face [m], > 0
};

struct NotchReport {
  std::size_t cut_bonds = 0;     // bonds removed
  double cut_facet_area_m2 = 0;  // their Voronoi facet areas (analysis/voronoi_cells.hpp), summed
  double nominal_area_m2 = 0;    // depth_m x the box's extent along the third axis
  double box_volume_m3 = 0;
  // The cut's crack surface per volume [1/m], as Engine::crack_area_density() counts broken bonds.
  double area_density_per_m() const { return box_volume_m3 > 0 ? cut_facet_area_m2 / box_volume_m3 : 0.0; }
};

// Whether the segment a-b meets the notch's half-plane in the box [lo, hi] (see above).
bool crosses_notch(const Vec3& a, const Vec3& b, const NotchSpec& notch, const Vec3& lo, const Vec3& hi);

// Checks the notch against the sample's box: the face's axis differs from the normal, the plane
// lies strictly inside the box, 0 < depth_m < the box's extent along the face's axis. Throws
// std::invalid_argument naming the offending field (normal, face, position_m or depth_m).
void check_notch(const NotchSpec& notch, const Vec3& lo, const Vec3& hi);

// Removes the bonds crossing the notch from `sample` (checked first, as check_notch does);
// the others keep their order.
NotchReport cut_notch(SampleGeometry& sample, const NotchSpec& notch);

}  // namespace dem
