// Builds a packed, Delaunay-bonded cubic sample (paper section 4.3).
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace dem {

// How the packing treats the cube's faces.
enum class PackingBoundary {
  walls,     // six rigid walls (paper section 4.3): the spheres lie inside the cube, and the
             // layers along the walls pack looser than the bulk
  periodic,  // a periodic cube, cut along its faces: the bulk packing of an unbounded sample,
             // the same at every size; the spheres' centres lie inside the cube, the spheres
             // cut by a face stick out of it
};

struct PackingSpec {
  std::size_t elements = 10000;        // target element count
  double box_side_m = 2.2e-3;          // cube side [m]
  double radius_range = 0.25;          // radii uniform in [r_mean (1 - range/2), r_mean (1 + range/2)]
  double solid_fraction = 0.60;        // target solid fraction, sets the mean radius
  std::uint64_t seed = 1;
  double face_tolerance = 0.25;        // an element is on a face when its surface is within
                                       // face_tolerance * r_mean of the box wall
  PackingBoundary boundary = PackingBoundary::periodic;
};

// "walls" or "periodic".
const char* packing_boundary_name(PackingBoundary b);

// Statistics of a built sample, for reports and tests.
struct SampleStats {
  std::size_t elements = 0;
  std::size_t bonds = 0;
  double coordination = 0;             // 2 bonds / elements
  double solid_fraction = 0;           // sphere volume / box volume
  double mean_radius_m = 0;
  std::array<double, 3> fabric_eigenvalues{};  // of (1/Nb) sum n (x) n over bonds, ascending
  std::size_t delaunay_edges = 0;      // before dropping
  std::size_t dropped_edges = 0;
  double max_overlap_ratio = 0;        // max (r_i + r_j - d_ij) / r_mean after packing
  std::size_t min_element_bonds = 0;   // fewest bonds of any element (0: an isolated element)
  double packing_seconds = 0;
};

// Progress callback: phase name and fraction done in [0, 1]. May be empty.
using BuildProgress = std::function<void(const std::string& phase, double fraction)>;

// Packs, bonds and reorders a sample on `threads` OpenMP threads (0: the OpenMP default).
// Deterministic for a given spec (seed included), on any thread count.
SampleGeometry build_sample(const PackingSpec& spec, SampleStats* stats = nullptr,
                            const BuildProgress& progress = {}, int threads = 0);

// The key of what build_sample(spec) builds: FNV-1a 64 (core/fnv1a.hpp) of kSampleBuilderVersion,
// every field of `spec` and the builder's fixed parameters (the defaults of PackingParams but
// its thread count, of RelaxParams but its threads and periodic, which the spec sets, and of
// BondRule). Two specs of the same key build the same sample, bit for bit, on any thread count.
std::uint64_t build_key(const PackingSpec& spec);

// The version of the builder's method: raised whenever build_sample gives other bits for a spec
// for a reason build_key does not see (a change of code rather than of a parameter).
inline constexpr std::uint32_t kSampleBuilderVersion = 1;

// Statistics of an existing sample (coordination, fabric, solid fraction).
SampleStats compute_stats(const SampleGeometry& sample);

}  // namespace dem
