// Voronoi cells by clipping (analysis/voronoi_cells.hpp).
//
// A cell is a convex polyhedron held as its faces' vertex loops (counter-clockwise seen from
// outside), each face tagged with the element whose bisector plane it lies in. A clip by the
// half-space n.x <= c cuts every loop (Sutherland-Hodgman) and closes the cut with one new face
// through the crossing points, ordered by angle about n. A vertex within kPlaneTolerance d of
// the plane (d = |n|, the distance between the two centres) counts as inside, so a plane that
// only touches the cell along an edge or at a vertex (a cubic lattice's diagonal neighbours,
// four or more cospherical centres) leaves it unchanged instead of cutting a sliver. Every
// step is plain arithmetic on the cell's own data in a fixed order: a cell's bits depend on
// the centres alone.
#include "thermodem/analysis/voronoi_cells.hpp"

#include "thermodem/core/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace dem {
namespace {

constexpr double kPlaneTolerance = 1e-12;  // relative to the centres' distance
constexpr double kPointTolerance = 1e-12;  // crossing points this close (relative) are one

struct Polyhedron {
  std::vector<Vec3> vertex;          // the loops, one after another
  std::vector<std::uint32_t> start;  // face f: vertex[start[f], start[f + 1])
  std::vector<Index> tag;            // per face: the neighbour, or kBoxFace

  std::size_t faces() const { return tag.size(); }
  void clear() {
    vertex.clear();
    start.assign(1, 0);
    tag.clear();
  }
  void close_face(Index t) {
    start.push_back(static_cast<std::uint32_t>(vertex.size()));
    tag.push_back(t);
  }
};

// The box [lo, hi] as a polyhedron: per axis a, its two faces, the (b, c) = (a + 1, a + 2)
// corners counter-clockwise about +e_a on the hi face and reversed on the lo face.
void box_polyhedron(const Vec3& lo, const Vec3& hi, Polyhedron& p) {
  p.clear();
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const double square[4][2] = {{lo[b], lo[c]}, {hi[b], lo[c]}, {hi[b], hi[c]}, {lo[b], hi[c]}};
    for (int side = 0; side < 2; ++side) {
      for (int k = 0; k < 4; ++k) {
        const int q = side == 1 ? k : 3 - k;
        Vec3 v;
        v[a] = side == 1 ? hi[a] : lo[a];
        v[b] = square[q][0];
        v[c] = square[q][1];
        p.vertex.push_back(v);
      }
      p.close_face(kBoxFace);
    }
  }
}

// A monotone stand-in for the angle of (x, y), in [0, 4): no library call, so no libm's bits.
double pseudo_angle(double x, double y) {
  const double s = std::fabs(x) + std::fabs(y);
  if (s == 0) return 0;
  if (y >= 0) return x >= 0 ? y / s : 1 - x / s;
  return x < 0 ? 2 - y / s : 3 + x / s;
}

struct Scratch {
  Polyhedron cell, next;
  std::vector<double> s;     // per loop vertex: n.x - c
  std::vector<Vec3> cap;     // crossing points of the clip under way
  std::vector<std::pair<double, Vec3>> ordered;
  std::vector<std::pair<double, Index>> candidates;  // (squared distance, element)
};

// Closes the cut of a clip by plane normal n with the crossing points in s.cap.
void close_cap(const Vec3& n, Index tag, double merge, Scratch& s) {
  if (s.cap.size() < 3) return;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& q : s.cap) centre += q;
  centre /= static_cast<double>(s.cap.size());
  const Vec3 unit = n.normalized();
  int axis = 0;  // the axis least along n
  for (int a = 1; a < 3; ++a)
    if (std::fabs(unit[a]) < std::fabs(unit[axis])) axis = a;
  const Vec3 u = unit.cross(Vec3::Unit(axis)).normalized(), w = unit.cross(u);  // u x w = unit
  s.ordered.clear();
  for (const Vec3& q : s.cap) s.ordered.emplace_back(pseudo_angle((q - centre).dot(u), (q - centre).dot(w)), q);
  std::sort(s.ordered.begin(), s.ordered.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    for (int k = 0; k < 3; ++k)
      if (a.second[k] != b.second[k]) return a.second[k] < b.second[k];
    return false;
  });
  const std::size_t first = s.next.vertex.size();
  for (const auto& [angle, q] : s.ordered)
    if (s.next.vertex.size() == first || (q - s.next.vertex.back()).squaredNorm() > merge)
      s.next.vertex.push_back(q);
  while (s.next.vertex.size() > first + 1 && (s.next.vertex.back() - s.next.vertex[first]).squaredNorm() <= merge)
    s.next.vertex.pop_back();
  if (s.next.vertex.size() - first < 3) {
    s.next.vertex.resize(first);
    return;
  }
  s.next.close_face(tag);
}

// Clips s.cell, the cell of the centre x, by the bisector plane of x and x + n: keeps
// n.(v - x) <= |n|^2 / 2 (relative to x, so the test's round-off scales with the cell, not with
// the box); false when no vertex lies outside.
bool clip(const Vec3& x, const Vec3& n, Index tag, Scratch& s) {
  const Polyhedron& p = s.cell;
  const double half = 0.5 * n.squaredNorm(), tol = kPlaneTolerance * n.squaredNorm();
  s.s.resize(p.vertex.size());
  bool outside = false;
  for (std::size_t k = 0; k < p.vertex.size(); ++k) {
    s.s[k] = n.dot(p.vertex[k] - x) - half;
    outside = outside || s.s[k] > tol;
  }
  if (!outside) return false;
  s.next.clear();
  s.cap.clear();
  for (std::size_t f = 0; f < p.faces(); ++f) {
    const std::size_t b = p.start[f], e = p.start[f + 1], first = s.next.vertex.size();
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t m = k + 1 < e ? k + 1 : b;
      const bool in_k = s.s[k] <= tol, in_m = s.s[m] <= tol;
      if (in_k) s.next.vertex.push_back(p.vertex[k]);
      if (in_k == in_m) continue;
      // From the inside end towards the outside end, so both faces of the edge get the same bits.
      const std::size_t i = in_k ? k : m, o = in_k ? m : k;
      const double t = std::clamp(s.s[i] / (s.s[i] - s.s[o]), 0.0, 1.0);
      const Vec3 q = p.vertex[i] + t * (p.vertex[o] - p.vertex[i]);
      s.next.vertex.push_back(q);
      s.cap.push_back(q);
    }
    if (s.next.vertex.size() - first >= 3) s.next.close_face(p.tag[f]);
    else s.next.vertex.resize(first);
  }
  const double scale = kPointTolerance * n.norm();
  close_cap(n, tag, scale * scale, s);
  std::swap(s.cell, s.next);
  return true;
}

// Twice a loop's vector area.
Vec3 twice_area(const Polyhedron& p, std::size_t f) {
  Vec3 a = Vec3::Zero();
  const Vec3& v0 = p.vertex[p.start[f]];
  for (std::size_t k = p.start[f] + 1; k + 1 < p.start[f + 1]; ++k)
    a += (p.vertex[k] - v0).cross(p.vertex[k + 1] - v0);
  return a;
}

double farthest_squared(const Polyhedron& p, const Vec3& x) {
  double r = 0;
  for (const Vec3& v : p.vertex) r = std::max(r, (v - x).squaredNorm());
  return r;
}

}  // namespace

struct VoronoiTessellation::Search {
  builder::CellList list;
  // Appends (squared distance, element) of every other centre within sqrt(r2) of x to out.
  void gather(const std::vector<Vec3>& c, Index self, double r2, std::vector<std::pair<double, Index>>& out) const {
    const builder::CellGrid& g = list.grid;
    const double r = std::sqrt(r2);
    const Vec3 x = c[self];
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = g.coord(x[a] - r, a);
      hi[a] = g.coord(x[a] + r, a);
    }
    for (int cz = lo[2]; cz <= hi[2]; ++cz)
      for (int cy = lo[1]; cy <= hi[1]; ++cy)
        for (int cx = lo[0]; cx <= hi[0]; ++cx) {
          const std::size_t cell = g.index(cx, cy, cz);
          for (Index k = list.start[cell]; k < list.start[cell + 1]; ++k) {
            const Index j = list.items[k];
            const double d2 = (c[j] - x).squaredNorm();
            if (j != self && d2 <= r2) out.emplace_back(d2, j);
          }
        }
  }
};

VoronoiTessellation::VoronoiTessellation(std::vector<Vec3> centres, const Vec3& lo, const Vec3& hi)
    : centres_(std::move(centres)), lo_(lo), hi_(hi), search_(std::make_unique<Search>()) {
  const double volume = (hi - lo).prod();
  const double spacing = centres_.empty() || !(volume > 0) ? 1.0 : std::cbrt(volume / static_cast<double>(centres_.size()));
  search_->list.build(builder::CellGrid::make(lo, hi, spacing), centres_, centres_.size());
}

VoronoiTessellation::~VoronoiTessellation() = default;

namespace {

// The cell of centre `self`: the box clipped by the neighbours by increasing distance (ties by
// index), first those within 2.5 mean spacings, then, while the cell still reaches further
// than half the search radius, those up to twice its farthest vertex.
void compute_cell(const std::vector<Vec3>& c, const VoronoiTessellation::Search& search, Index self, const Vec3& lo,
                  const Vec3& hi, Scratch& s) {
  const Vec3 x = c[self];
  box_polyhedron(lo, hi, s.cell);
  if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) {
    s.cell.clear();
    return;
  }
  const double spacing = search.list.grid.cell;
  double searched = 0, radius2 = 6.25 * spacing * spacing;
  double reach2 = 4 * farthest_squared(s.cell, x);  // (2 |v - x|_max)^2
  while (searched < reach2) {
    s.candidates.clear();
    search.gather(c, self, radius2, s.candidates);
    std::sort(s.candidates.begin(), s.candidates.end());
    for (const auto& [d2, j] : s.candidates) {
      if (d2 <= searched) continue;
      if (d2 > reach2) break;
      const Vec3 n = c[j] - x;
      if (clip(x, n, j, s)) reach2 = 4 * farthest_squared(s.cell, x);
    }
    searched = radius2;
    radius2 = std::max(reach2, 4 * radius2);
    if (s.candidates.size() + 1 >= c.size()) break;  // every centre seen
  }
}

// The box face (dem::Face) a face of the box's planes lies on, from its outward area vector: its
// vertices keep the plane's coordinate exactly, so the vector lies along the plane's normal.
int box_face_of(const Vec3& area_vector) {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(area_vector[a]) > std::fabs(area_vector[axis])) axis = a;
  return 2 * axis + (area_vector[axis] > 0 ? 1 : 0);
}

VoronoiCell to_cell(const Polyhedron& p) {
  VoronoiCell out;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : p.vertex) centre += v;
  if (!p.vertex.empty()) centre /= static_cast<double>(p.vertex.size());
  for (std::size_t f = 0; f < p.faces(); ++f) {
    const Vec3 a2 = twice_area(p, f);
    const double area = 0.5 * a2.norm();
    if (area > 0) out.faces.push_back({p.tag[f], area, p.tag[f] == kBoxFace ? box_face_of(a2) : -1});
    out.volume_m3 += a2.dot(p.vertex[p.start[f]] - centre) / 6.0;  // the cone over the face
  }
  return out;
}

}  // namespace

VoronoiCell VoronoiTessellation::cell(Index e) const {
  thread_local Scratch s;  // the clip's buffers keep their capacity from cell to cell
  compute_cell(centres_, *search_, e, lo_, hi_, s);
  return to_cell(s.cell);
}

namespace {

std::vector<Vec3> centre_list(const Vec3Array& position) {
  std::vector<Vec3> centres(position.size());
  for (std::size_t e = 0; e < centres.size(); ++e) centres[e] = position.get(e);
  return centres;
}

// The team members that compute n cells: at least 256 cells each.
int cell_threads(std::size_t n, int threads) {
  return std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n / 256, 1))));
}

}  // namespace

VoronoiMeasures voronoi_measures(const Vec3Array& reference_position, const Vec3& lo, const Vec3& hi,
                                 const BondState& bonds, const Adjacency& adjacency, ThreadTeam& team, int threads) {
  const std::size_t n = reference_position.size();
  const VoronoiTessellation tess(centre_list(reference_position), lo, hi);
  VoronoiMeasures out;
  out.facet_area.assign(bonds.size(), 0.0);
  const int members = cell_threads(n, threads);
  // Each member's box-face shares for its range of elements, joined in member order below.
  std::vector<std::array<std::vector<BoxFaceShare>, kFaceCount>> shares(static_cast<std::size_t>(members));
  team.run(members, [&](int t, int count) {
    for (std::size_t e = n * t / count; e < n * (t + 1) / count; ++e) {
      const VoronoiCell cell = tess.cell(static_cast<Index>(e));
      // The bonds whose i end is e read their facets from this cell.
      for (std::uint32_t k = adjacency.offset[e]; k < adjacency.offset[e + 1]; ++k) {
        if (adjacency.entry[k] & 1u) continue;
        const std::size_t b = adjacency.entry[k] >> 1;
        for (const VoronoiFace& f : cell.faces)
          if (f.neighbour == bonds.j[b]) out.facet_area[b] = f.area_m2;
      }
      std::array<double, kFaceCount> area{};
      for (const VoronoiFace& f : cell.faces)
        if (f.box_face >= 0) area[f.box_face] += f.area_m2;
      for (int f = 0; f < kFaceCount; ++f)
        if (area[f] > 0) shares[t][f].push_back({static_cast<Index>(e), area[f]});
    }
  });
  for (const auto& member : shares)
    for (int f = 0; f < kFaceCount; ++f) out.box_face[f].insert(out.box_face[f].end(), member[f].begin(), member[f].end());
  return out;
}

}  // namespace dem
