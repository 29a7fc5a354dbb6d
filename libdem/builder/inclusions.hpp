// Random spherical inclusions in a built sample (paper section 6): a second phase made of
// non-overlapping spheres whose centres are uniform in the sample's box, so that spheres
// near a face are cut by it (paper Figure 13a). Each element takes its phase from its
// centre: Phase::inclusion when the centre lies inside an inclusion, else Phase::matrix.
//
// Placement (deterministic for a seed: std::mt19937_64 and a fixed uniform mapping):
//   1. Random sequential addition: radii uniform in mean (1 +- spread), centres uniform in
//      the box, a candidate kept when it overlaps no earlier inclusion (d >= r_i + r_j).
//      A candidate that overlaps is first pushed out of the spheres it overlaps (by the
//      overlap depths, at most 3 times, its centre kept in the box): at low fractions
//      nearly every first candidate is free, near jamming this finds the cavity next to the
//      random point instead of discarding it. The fraction counted is geometric: the exact
//      volume of (sphere ∩ box) summed over the inclusions, divided by the box volume.
//   2. Landing on the target: when a candidate would reach or pass the target, its radius
//      is reduced (within the allowed spread) so that the fraction lands on the target.
//      When even the smallest allowed radius overshoots, up to 4000 more centres are tried
//      for one that lands (a sphere cut by a face is smaller); failing that, the candidate
//      that overshoots least is placed at the smallest radius and every other radius is
//      narrowed, r_i -> r_min + s (r_i - r_min) with one s in [0, 1] (typically s > 0.95:
//      the radii stay uniform, on a slightly narrower range). The achieved fraction is the
//      target to ~1e-12. Only without a spread (radius_spread = 0) is landing impossible:
//      the closer of "stop here" and "place the best candidate" is taken (off by at most a
//      fraction of one inclusion's volume, ~6e-4 of the box for the paper's sizes).
//   3. Random sequential addition jams near 38 %; the paper goes to 45 %. When a round of
//      max(1000, count) candidates fails, the existing inclusions are shaken by two sweeps
//      of Monte Carlo moves (random displacements with a step adapted to ~30 % acceptance,
//      accepted only when the moved sphere overlaps nothing, keeps its centre in the box and
//      keeps the fraction below the target), which opens room, and placement is retried.
//      For the paper's 2.2 mm cube and 250 um radii: 45 % in ~10 ms, 50 % in ~1 s for most
//      seeds; after 1000 failed rounds for one inclusion (~55 %) it gives up with
//      std::invalid_argument.
// Near the faces the centres are denser than in the bulk at high fractions (a sphere cut
// by a face has fewer neighbours; with the Monte Carlo moves, the layering of a hard-sphere
// fluid at a wall): this is the geometry, not a bias of the placement.
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem {

struct InclusionSpec {
  double volume_fraction = 0.30;   // target: inclusion volume inside the box / box volume, in [0, 0.6]
  double mean_radius_m = 250e-6;   // paper: 250 um
  double radius_spread = 0.10;     // radii uniform in mean (1 +- spread), spread in [0, 1)
  std::uint64_t seed = 1;
  bool centred_single = false;     // one inclusion of mean_radius at the box centre (Selsing
                                   // check); volume_fraction ignored
};

struct Inclusion {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  std::size_t elements = 0;        // elements whose centre lies inside
};

struct InclusionReport {
  double target_fraction = 0;      // spec.volume_fraction; for centred_single, the geometric one
  double geometric_fraction = 0;   // sum of exact (sphere ∩ box) volumes / box volume
  double element_fraction = 0;     // sum of inclusion-element sphere volumes / all element volumes
  std::size_t inclusion_elements = 0;
  double elements_per_inclusion = 0;  // mean over inclusions that hold at least one element
  std::vector<Inclusion> inclusions;
};

// Places the inclusions in sample's box and sets sample.phase for every element (all
// previous phases are overwritten). Throws std::invalid_argument for an impossible spec
// (fraction out of [0, 0.6], radius <= 0, spread out of [0, 1), an empty box, far too many
// inclusions, or a target that could not be reached).
InclusionReport add_inclusions(SampleGeometry& sample, const InclusionSpec& spec);

// Volume of the intersection of a sphere with the axis-aligned box [box_min, box_max]:
// closed forms when at most one axis cuts the sphere, otherwise a 1-D Gauss-Legendre
// quadrature of the exact disk ∩ rectangle area over the polar angle (split at every kink
// of the integrand), accurate to ~1e-10 of the sphere's volume or better.
double clipped_sphere_volume(const Vec3& centre, double radius, const Vec3& box_min,
                             const Vec3& box_max);

}  // namespace dem
