#include "thermodem/builder/notch.hpp"

#include "thermodem/analysis/voronoi_cells.hpp"

#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

int face_axis(Face f) { return static_cast<int>(f) / 2; }
bool face_is_plus(Face f) { return static_cast<int>(f) % 2 == 1; }
const char kAxisName[3] = {'x', 'y', 'z'};

// Distance of coordinate v along the face's axis from the face, into the box.
double from_face(double v, const NotchSpec& n, const Vec3& lo, const Vec3& hi) {
  const int a = face_axis(n.face);
  return face_is_plus(n.face) ? hi[a] - v : v - lo[a];
}

}  // namespace

bool crosses_notch(const Vec3& a, const Vec3& b, const NotchSpec& n, const Vec3& lo, const Vec3& hi) {
  const int k = n.normal_axis;
  const double da = a[k] - n.position_m, db = b[k] - n.position_m;
  if (!((da < 0 && db > 0) || (da > 0 && db < 0))) return false;
  const int f = face_axis(n.face);
  const double t = da / (da - db);  // in (0, 1): where the segment passes the plane
  return from_face(a[f] + t * (b[f] - a[f]), n, lo, hi) < n.depth_m;
}

void check_notch(const NotchSpec& n, const Vec3& lo, const Vec3& hi) {
  auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument(field + ": " + what);
  };
  if (n.normal_axis < 0 || n.normal_axis > 2) fail("normal", "must be x, y or z");
  const int f = face_axis(n.face), k = n.normal_axis;
  std::ostringstream msg;
  if (f == k) {
    msg << "must be a face across the notch plane (not " << kAxisName[k] << "_minus or " << kAxisName[k]
        << "_plus, whose normal is the plane's), got " << kFaceNames[static_cast<int>(n.face)];
    fail("face", msg.str());
  }
  if (!(n.position_m > lo[k] && n.position_m < hi[k])) {
    msg << "must lie strictly inside the box along " << kAxisName[k] << ", (" << lo[k] << ", " << hi[k]
        << ") m, got " << n.position_m;
    fail("position_m", msg.str());
  }
  if (!(n.depth_m > 0 && n.depth_m < hi[f] - lo[f])) {
    msg << "must be > 0 and < the box's extent along " << kAxisName[f] << " (" << hi[f] - lo[f] << " m), got "
        << n.depth_m;
    fail("depth_m", msg.str());
  }
}

NotchReport cut_notch(SampleGeometry& g, const NotchSpec& n) {
  check_notch(n, g.box_min, g.box_max);
  NotchReport r;
  const Vec3 extent = g.box_max - g.box_min;
  const int third = 3 - n.normal_axis - face_axis(n.face);
  r.nominal_area_m2 = n.depth_m * extent[third];
  r.box_volume_m3 = extent.prod();
  std::vector<BondPair> kept, cut;
  kept.reserve(g.bonds.size());
  for (const BondPair& b : g.bonds)
    (crosses_notch(g.position[b.i], g.position[b.j], n, g.box_min, g.box_max) ? cut : kept).push_back(b);
  r.cut_bonds = cut.size();
  if (!cut.empty()) {  // the cut bonds' facets, as the engine's crack_area_density() takes them
    const VoronoiTessellation cells(g.position, g.box_min, g.box_max);
    for (const BondPair& b : cut)
      for (const VoronoiFace& face : cells.cell(b.i).faces)
        if (face.neighbour == b.j) r.cut_facet_area_m2 += face.area_m2;
  }
  g.bonds = std::move(kept);
  return r;
}

}  // namespace dem
