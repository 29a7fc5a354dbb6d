// build_sample: packing (packing.cpp), Hilbert renumbering, Delaunay bonds, face sets.
#include "thermodem/builder/sample_builder.hpp"

#include "thermodem/analysis/fabric.hpp"
#include "thermodem/core/cell_grid.hpp"
#include "thermodem/builder/delaunay_bonds.hpp"
#include "thermodem/builder/packing.hpp"
#include "thermodem/builder/relaxation.hpp"
#include "thermodem/core/fnv1a.hpp"
#include "thermodem/builder/space_filling_curve.hpp"
#include "thermodem/core/types.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace dem {
namespace {

// Face sets: an element is on the wall when its surface is within tol of it.
std::array<std::vector<Index>, kFaceCount> face_sets(const SampleGeometry& s, double tol) {
  std::array<std::vector<Index>, kFaceCount> faces;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3& p = s.position[k];
    const double r = s.radius[k];
    for (int a = 0; a < 3; ++a) {
      if (p[a] - r <= s.box_min[a] + tol) faces[2 * a].push_back(static_cast<Index>(k));
      if (p[a] + r >= s.box_max[a] - tol) faces[2 * a + 1].push_back(static_cast<Index>(k));
    }
  }
  return faces;  // ids pushed in increasing order: already sorted
}

// Largest pair overlap r_i + r_j - d_ij over all pairs (cell list), 0 when none.
double max_pair_overlap(const SampleGeometry& s) {
  if (s.size() == 0) return 0;
  const double rmax = *std::max_element(s.radius.begin(), s.radius.end());
  builder::CellList cells;
  cells.build(builder::CellGrid::make(s.box_min, s.box_max, 2 * rmax), s.position, s.size());
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    cells.for_each_near(s.position[i], [&](Index j) {
      if (j <= i) return;
      const double sum = s.radius[i] + s.radius[j];
      const double d2 = (s.position[i] - s.position[j]).squaredNorm();
      if (d2 < sum * sum) worst = std::max(worst, sum - std::sqrt(d2));
    });
  return worst;
}

// Continues the key `h` over the bytes of one value (a double's bits, an integer widened to 64).
template <class T>
void mix(std::uint64_t& h, T value) {
  if constexpr (std::is_floating_point_v<T>) {
    const double v = value;
    h = fnv1a(&v, sizeof v, h);
  } else {
    const auto v = static_cast<std::uint64_t>(value);
    h = fnv1a(&v, sizeof v, h);
  }
}

// A field added to one of these structs must join build_key: these sizes say when one was.
static_assert(sizeof(PackingSpec) == 56, "a new PackingSpec field: add it to build_key");
static_assert(sizeof(builder::PackingParams) == 56, "a new PackingParams field: add it to build_key");
static_assert(sizeof(builder::RelaxParams) == 72, "a new RelaxParams field: add it to build_key");
static_assert(sizeof(builder::BondRule) == 16, "a new BondRule field: add it to build_key");

// Call the progress callback if there is one.
void report(const BuildProgress& progress, const char* phase, double fraction) {
  if (progress) progress(phase, fraction);
}

}  // namespace

const char* packing_boundary_name(PackingBoundary b) {
  return b == PackingBoundary::periodic ? "periodic" : "walls";
}

// Packs, renumbers along a Hilbert curve, bonds by Delaunay and lists the faces.
SampleGeometry build_sample(const PackingSpec& spec, SampleStats* stats,
                            const BuildProgress& progress, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  builder::PackingParams params;
  params.threads = threads;
  builder::PackResult pk = builder::pack_spheres(spec, params, progress);
  const double pack_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  SampleGeometry s;
  s.box_min = Vec3::Zero();
  s.box_max = Vec3::Constant(spec.box_side_m);
  s.seed = spec.seed;

  // Renumber along the Hilbert curve of the centres (bonds are built on the new ids).
  report(progress, "reorder", 0.0);
  const std::vector<Index> order = hilbert_order(pk.position, s.box_min, s.box_max);
  s.position.resize(order.size());
  s.radius.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    s.position[k] = pk.position[order[k]];
    s.radius[k] = pk.radius[order[k]];
  }
  s.phase.assign(s.size(), Phase::matrix);
  report(progress, "reorder", 1.0);

  report(progress, "delaunay", 0.0);
  const builder::BondRule rule;
  builder::BondSelection sel = builder::select_bonds(s.position, s.radius, rule);
  s.bonds = std::move(sel.bonds);  // i < j, sorted by (i, j)
  report(progress, "delaunay", 1.0);

  s.faces = face_sets(s, spec.face_tolerance * pk.nominal_mean_radius);

  std::ostringstream prov;
  prov.precision(17);
  prov << "thermodem sample builder (paper 4.3): elements=" << spec.elements
       << " box_side_m=" << spec.box_side_m << " radius_range=" << spec.radius_range
       << " solid_fraction=" << spec.solid_fraction << " seed=" << spec.seed
       << " face_tolerance=" << spec.face_tolerance
       << " boundary=" << packing_boundary_name(spec.boundary)
       << "; random sequential filling (max " << params.fill_max_failures
       << " failures in a row) placed " << pk.filled << ", " << pk.batches
       << " forced-insertion batches of " << params.batch_fraction << " N (best of "
       << params.insert_candidates << " places), FIRE relaxation to max overlap "
       << params.overlap_tolerance << " r_mean (" << pk.relax_iterations
       << " iterations, final max overlap " << pk.max_overlap_ratio << ")"
       << "; Delaunay bonds, gap rule ratio " << rule.max_gap_ratio << ", min bonds "
       << rule.min_bonds << " (" << sel.delaunay_edges << " edges, " << sel.dropped_edges
       << " dropped, " << sel.restored_edges << " restored); Hilbert order";
  s.provenance = prov.str();

  if (stats) {
    *stats = compute_stats(s);
    stats->delaunay_edges = sel.delaunay_edges;
    stats->dropped_edges = sel.dropped_edges;
    stats->packing_seconds = pack_seconds;
  }
  return s;
}

std::uint64_t build_key(const PackingSpec& spec) {
  std::uint64_t h = kFnvOffset;
  mix(h, kSampleBuilderVersion);
  mix(h, spec.elements);
  mix(h, spec.box_side_m);
  mix(h, spec.radius_range);
  mix(h, spec.solid_fraction);
  mix(h, spec.seed);
  mix(h, spec.face_tolerance);
  mix(h, static_cast<int>(spec.boundary));
  const builder::PackingParams p;  // threads: the result does not depend on them
  mix(h, p.fill_max_failures);
  mix(h, p.batch_fraction);
  mix(h, p.insert_candidates);
  mix(h, p.overlap_tolerance);
  mix(h, p.batch_relax_iterations);
  mix(h, p.final_relax_iterations);
  const builder::RelaxParams r;  // tolerance and max_iterations set from PackingParams, periodic
                                 // from the spec, threads without effect; the rest as they are
  mix(h, r.skin);
  mix(h, r.dt_start);
  mix(h, r.dt_max);
  mix(h, r.stall_window);
  mix(h, r.stall_ratio);
  mix(h, r.parallel_min_elements);
  const builder::BondRule b;
  mix(h, b.max_gap_ratio);
  mix(h, b.min_bonds);
  return h;
}

// Coordination, solid fraction, mean radius, bond fabric, overlap and weakest element.
SampleStats compute_stats(const SampleGeometry& s) {
  SampleStats st;
  st.elements = s.size();
  st.bonds = s.bonds.size();
  if (st.elements == 0) return st;
  st.coordination = 2.0 * st.bonds / st.elements;
  double volume = 0, rsum = 0;
  for (const double r : s.radius) {
    volume += sphere_volume(r);
    rsum += r;
  }
  st.solid_fraction = volume / (s.box_max - s.box_min).prod();
  st.mean_radius_m = rsum / st.elements;

  st.fabric_eigenvalues = bond_fabric(s.position, s.bonds).eigenvalues;
  std::vector<std::size_t> degree(st.elements, 0);
  for (const BondPair& b : s.bonds) {
    ++degree[b.i];
    ++degree[b.j];
  }
  st.min_element_bonds = *std::min_element(degree.begin(), degree.end());
  st.max_overlap_ratio = max_pair_overlap(s) / st.mean_radius_m;
  return st;
}

}  // namespace dem
