// The Voronoi tessellation clipped to the box (analysis/voronoi_cells.hpp), the bonds' facet
// areas and the crack surface per volume S_c: closed forms, the divergence theorem, the tiling
// of the box, CGAL's Delaunay edges and the thread count.
#include <catch2/catch.hpp>

#include "support/bits.hpp"
#include "support/lattice.hpp"
#include "support/small_sample.hpp"
#include "thermodem/analysis/voronoi_cells.hpp"
#include "thermodem/builder/delaunay_bonds.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/engine/engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <set>
#include <utility>
#include <vector>

using namespace dem;

namespace {

// A packed sample of 1,500 elements (the periodic packing cut along the faces, the default).
const SampleGeometry& packed_sample() { return testing::small_packed_sample(); }

Engine engine_of(const SampleGeometry& g, int threads = 1) {
  EngineSettings s;
  s.threads = threads;
  return Engine(g, {testing::glass()}, s);
}

double box_volume(const SampleGeometry& g) { return (g.box_max - g.box_min).prod(); }

}  // namespace

TEST_CASE("simple cubic lattice: every face a^2, every cell a^3, diagonal neighbours no face", "[voronoi]") {
  const double a = 1e-4;
  const int n = 5;
  const SampleGeometry g = testing::cubic_lattice(n, a);  // bonds to the 6 nearest and 12 face diagonals
  const Engine e = engine_of(g);
  const BondStore& b = e.bonds();
  std::size_t nearest = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double d = (g.position[b.j[k]] - g.position[b.i[k]]).norm();
    if (d < 1.2 * a) {
      ++nearest;
      CHECK(b.facet_area[k] == Approx(a * a).epsilon(1e-9));
    } else {
      CHECK(b.facet_area[k] <= 1e-9 * a * a);  // cells that share an edge only
    }
  }
  CHECK(nearest == static_cast<std::size_t>(3 * n * n * (n - 1)));
  const VoronoiTessellation t(g.position, g.box_min, g.box_max);
  for (Index c = 0; c < g.size(); ++c) {
    const VoronoiCell cell = t.cell(c);
    CHECK(cell.volume_m3 == Approx(a * a * a).epsilon(1e-9));
    REQUIRE(cell.faces.size() == 6);  // the box clips the boundary cells to cubes too
    for (const VoronoiFace& f : cell.faces) CHECK(f.area_m2 == Approx(a * a).epsilon(1e-9));
  }
}

TEST_CASE("packed sample: interior cells obey the divergence theorem and all cells tile the box", "[voronoi]") {
  const SampleGeometry& g = packed_sample();
  const VoronoiTessellation t(g.position, g.box_min, g.box_max);
  const std::vector<BondPair> delaunay = builder::delaunay_edges(g.position);
  std::set<std::pair<Index, Index>> edges;
  for (const BondPair& p : delaunay) edges.insert({p.i, p.j});
  const double h2 = std::pow(box_volume(g) / static_cast<double>(g.size()), 2.0 / 3.0);  // mean spacing squared
  double total = 0;
  std::size_t interior = 0;
  for (Index c = 0; c < g.size(); ++c) {
    const VoronoiCell cell = t.cell(c);
    total += cell.volume_m3;
    REQUIRE(cell.volume_m3 > 0);
    bool on_box = false;
    double cones = 0;  // sum over faces of A_f h_f / 3, h_f = d_ij / 2 the centre's distance to the face
    for (const VoronoiFace& f : cell.faces) {
      if (f.neighbour == kBoxFace) {
        on_box = true;
        continue;
      }
      cones += f.area_m2 * (g.position[f.neighbour] - g.position[c]).norm() / 6.0;
      // Every face of any size is dual to an edge of CGAL's Delaunay triangulation.
      if (f.area_m2 > 1e-9 * h2) CHECK(edges.count({std::min(c, f.neighbour), std::max(c, f.neighbour)}) == 1);
    }
    if (on_box) continue;
    ++interior;
    CHECK(cones == Approx(cell.volume_m3).epsilon(1e-9));
  }
  CHECK(interior > g.size() / 3);
  CHECK(total == Approx(box_volume(g)).epsilon(1e-9));
}

TEST_CASE("a bond's facet is the same face seen from either cell", "[voronoi]") {
  const SampleGeometry& g = packed_sample();
  const Engine e = engine_of(g);
  const VoronoiTessellation t(g.position, g.box_min, g.box_max);
  const BondStore& b = e.bonds();
  const double h2 = std::pow(box_volume(g) / static_cast<double>(g.size()), 2.0 / 3.0);
  std::size_t with_face = 0;
  for (std::size_t k = 0; k < b.size(); k += 7) {
    double from_j = 0;
    for (const VoronoiFace& f : t.cell(b.j[k]).faces)
      if (f.neighbour == b.i[k]) from_j = f.area_m2;
    CHECK(std::fabs(b.facet_area[k] - from_j) <= 1e-9 * h2);
    with_face += b.facet_area[k] > 0;
  }
  CHECK(with_face > b.size() / 7 * 9 / 10);  // nearly every bond has a facet: Delaunay edges in the box
}

TEST_CASE("S_c: 0 unbroken, the broken bonds' facet areas over the volume after breaking", "[voronoi][failure]") {
  const SampleGeometry& g = packed_sample();
  const Engine intact = engine_of(g);
  CHECK(intact.crack_area_density() == 0.0);
  EngineState s = intact.state();
  double area = 0;
  std::size_t chosen = 0;
  for (std::size_t k = 5; k < s.bonds.size(); k += 17) {
    s.bonds.broken[k] = 1;
    area += intact.bonds().facet_area[k];
    ++chosen;
  }
  REQUIRE(area > 0);
  const Engine broken(std::move(s));
  CHECK(broken.broken_bonds() == chosen);
  CHECK(testing::same_bits(broken.bonds().facet_area, intact.bonds().facet_area));  // derived again, the same
  CHECK(broken.crack_area_density() == Approx(area / box_volume(g)).epsilon(1e-12));
  // Every bond broken: the whole facet area of the bond network, which the box's volume bounds
  // from below by the divergence theorem (sum A d / 6 over interior faces <= V).
  EngineState all = intact.state();
  std::fill(all.bonds.broken.begin(), all.bonds.broken.end(), 1);
  const Engine cracked(std::move(all));
  double cones = 0;
  for (std::size_t k = 0; k < g.bonds.size(); ++k)
    cones += cracked.bonds().facet_area[k] * (g.position[g.bonds[k].j] - g.position[g.bonds[k].i]).norm() / 3.0;
  CHECK(cones <= box_volume(g) * (1 + 1e-9));  // each facet is the base of two cones, one per cell
  CHECK(cones > 0.8 * box_volume(g));          // the box faces' cones and the dropped edges' are the rest
}

TEST_CASE("facet areas are bit-identical on any thread count", "[voronoi][threads][determinism]") {
  const SampleGeometry& g = packed_sample();
  const Engine one = engine_of(g, 1);
  for (int threads : {2, 3}) {
    const Engine more = engine_of(g, threads);
    CHECK(testing::same_bits(more.bonds().facet_area, one.bonds().facet_area));
  }
}

TEST_CASE("the engine's one computation of the cells gives each cell's own facet areas and box-face shares",
          "[voronoi][conduction][threads]") {
  // The reference: every cell computed alone, as the facet areas and the conduction's box faces
  // each computed them before sharing one computation. Both read the same polyhedra, so the
  // shared cells must give the same bits.
  const SampleGeometry& g = packed_sample();
  std::vector<Vec3> centres(g.position.begin(), g.position.end());
  const VoronoiTessellation tess(centres, g.box_min, g.box_max);
  std::vector<double> area(g.bonds.size(), 0.0);
  std::array<std::vector<BoxFaceShare>, kFaceCount> shares;
  for (std::size_t e = 0; e < g.size(); ++e) {
    const VoronoiCell cell = tess.cell(static_cast<Index>(e));
    std::array<double, kFaceCount> on_box{};
    for (const VoronoiFace& f : cell.faces)
      if (f.box_face >= 0) on_box[f.box_face] += f.area_m2;
    for (int f = 0; f < kFaceCount; ++f)
      if (on_box[f] > 0) shares[f].push_back({static_cast<Index>(e), on_box[f]});
    for (std::size_t b = 0; b < g.bonds.size(); ++b)
      if (g.bonds[b].i == e)
        for (const VoronoiFace& f : cell.faces)
          if (f.neighbour == g.bonds[b].j) area[b] = f.area_m2;
  }
  for (int threads : {1, 2, 3}) {
    const Engine engine = engine_of(g, threads);
    CHECK(testing::same_bits(engine.bonds().facet_area, area));
    for (int f = 0; f < kFaceCount; ++f) {
      const std::vector<BoxFaceShare>& got = engine.box_face_shares()[f];
      REQUIRE(got.size() == shares[f].size());
      CHECK(!got.empty());  // every face of a packed box has shares
      for (std::size_t k = 0; k < got.size(); ++k) {
        CHECK(got[k].element == shares[f][k].element);
        CHECK(std::memcmp(&got[k].area_m2, &shares[f][k].area_m2, sizeof(double)) == 0);
      }
    }
    // A restored engine derives the same cells again.
    const Engine restored(engine.state());
    CHECK(testing::same_bits(restored.bonds().facet_area, area));
    for (int f = 0; f < kFaceCount; ++f) CHECK(restored.box_face_shares()[f].size() == shares[f].size());
  }
}
