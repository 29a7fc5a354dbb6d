// Packing of a cubic box with polydisperse spheres (paper section 4.3, steps 1 and 2):
// random sequential filling without overlap while free places are found, then forced
// insertions in batches, each followed by a FIRE relaxation of the overlaps.
//
// The cube is periodic by default (PackingSpec::boundary), and the sample is that periodic
// packing cut along the cube's faces, as a specimen is cut from a block. Packed against six
// walls instead (the paper's box), the layers along the walls pack looser than the bulk; since
// the whole cube holds the target fraction, the bulk of a small sample packs denser than a
// large one's (0.655 at 2,000 elements, 0.607 at 1,000,000, for 0.60), and micro parameters
// calibrated on one size would carry that size's bulk. Periodic, the bulk holds the target at
// every size, with the same coordination (BENCHMARKS.md, "Packing").
#pragma once

#include "thermodem/builder/sample_builder.hpp"

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace dem::builder {

// Tuning of the packing algorithm (internal; the defaults are the documented method).
struct PackingParams {
  std::size_t fill_max_failures = 2000;   // filling stops after this many failed tries in a row
  double batch_fraction = 0.02;           // forced insertions per batch, fraction of N
  std::size_t insert_candidates = 32;     // random places tried per forced insertion (least
                                          // overlapping one kept)
  double overlap_tolerance = 0.01;        // relaxations stop below this max overlap / r_mean
  std::size_t batch_relax_iterations = 3000;
  std::size_t final_relax_iterations = 50000;
  int threads = 0;                        // OpenMP threads of the relaxations (0: the OpenMP
                                          // default); the result does not depend on it
};

// Packed spheres in SI units, all inside [0, side]^3.
struct PackResult {
  std::vector<Vec3> position;
  std::vector<double> radius;
  double nominal_mean_radius = 0;   // r_mean of the radius distribution
  std::size_t filled = 0;           // elements placed by the random sequential filling
  std::size_t batches = 0;          // forced-insertion batches
  std::size_t relax_iterations = 0; // FIRE iterations, all relaxations
  double max_overlap_ratio = 0;     // after the final relaxation (pairs and walls) / r_mean
  bool converged = false;           // final relaxation reached the tolerance
};

// r_mean such that N spheres with radii uniform in r_mean [1 - range/2, 1 + range/2] fill
// solid_fraction of the cube: E[r^3] = r_mean^3 (1 + (range/2)^2), so
// N 4/3 pi r_mean^3 (1 + (range/2)^2) = phi side^3.
double nominal_mean_radius(const PackingSpec& spec);

// Uniform double in [0, 1) from the top 53 bits of one mt19937_64 draw (portable).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Packs spec.elements spheres; deterministic for a given spec.
PackResult pack_spheres(const PackingSpec& spec, const PackingParams& params,
                        const BuildProgress& progress);

}  // namespace dem::builder
