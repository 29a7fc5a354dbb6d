// Random sequential filling, forced insertions and FIRE relaxations (paper section 4.3).
// Internally everything is normalised by the nominal mean radius (r_mean = 1).
#include "thermodem/builder/packing.hpp"

#include "thermodem/core/cell_grid.hpp"
#include "thermodem/builder/relaxation.hpp"
#include "thermodem/builder/space_filling_curve.hpp"
#include "thermodem/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem::builder {
namespace {

// Checks the spec and throws std::invalid_argument on nonsense.
void validate(const PackingSpec& spec) {
  if (spec.elements < 5) throw std::invalid_argument("build_sample: need at least 5 elements");
  if (spec.elements > std::numeric_limits<Index>::max() / 2)
    throw std::invalid_argument("build_sample: too many elements");
  if (!(spec.box_side_m > 0)) throw std::invalid_argument("build_sample: box side must be > 0");
  if (!(spec.radius_range >= 0 && spec.radius_range < 2))
    throw std::invalid_argument("build_sample: radius_range must be in [0, 2)");
  if (!(spec.solid_fraction > 0 && spec.solid_fraction <= 0.66))
    throw std::invalid_argument("build_sample: solid_fraction must be in (0, 0.66]");
}

// Random centre keeping a sphere of radius r inside [0, side]^3 (walls), or anywhere in the
// periodic cube.
Vec3 random_centre(std::mt19937_64& rng, double r, const PackBox& box) {
  Vec3 p;
  const double lo = box.periodic ? 0.0 : r, span = box.periodic ? box.side : box.side - 2 * r;
  for (int a = 0; a < 3; ++a) p[a] = lo + span * uniform01(rng);
  return box.wrap(p);
}

// Largest overlap r + r_j - d_j of a sphere (p, r) with the spheres in the grid.
double worst_overlap(const LinkedCells& grid, const PackBox& box, const std::vector<Vec3>& pos,
                     const std::vector<double>& rad, const Vec3& p, double r, double stop_above) {
  double worst = -std::numeric_limits<double>::infinity();
  grid.for_each_near(p, [&](Index j) {
    const double s = r + rad[j];
    const double d2 = box.separation(p, pos[j]).squaredNorm();
    if (d2 < s * s) worst = std::max(worst, s - std::sqrt(d2));
    return worst < stop_above;
  });
  return worst;
}

// Renumbers the first count spheres along a Hilbert curve, for memory locality.
void sort_spatially(std::vector<Vec3>& pos, std::vector<double>& rad, std::size_t count,
                    double side) {
  const std::vector<Vec3> p(pos.begin(), pos.begin() + count);
  const std::vector<Index> order = hilbert_order(p, Vec3::Zero(), Vec3::Constant(side));
  const std::vector<double> r(rad.begin(), rad.begin() + count);
  for (std::size_t k = 0; k < count; ++k) {
    pos[k] = p[order[k]];
    rad[k] = r[order[k]];
  }
}

// Call the progress callback if there is one.
void report(const BuildProgress& progress, const char* phase, double fraction) {
  if (progress) progress(phase, std::clamp(fraction, 0.0, 1.0));
}

}  // namespace

// Inverts phi side^3 = N 4/3 pi r_mean^3 (1 + h^2), h = range / 2.
double nominal_mean_radius(const PackingSpec& spec) {
  const double h = 0.5 * spec.radius_range;
  const double volume = spec.solid_fraction * std::pow(spec.box_side_m, 3);
  return std::cbrt(volume / (static_cast<double>(spec.elements) * 4.0 / 3.0 * kPi * (1 + h * h)));
}

// Fill, then batches of forced insertions + relaxation, then a final relaxation.
PackResult pack_spheres(const PackingSpec& spec, const PackingParams& params,
                        const BuildProgress& progress) {
  validate(spec);
  PackResult res;
  const std::size_t n = spec.elements;
  const double r_mean = nominal_mean_radius(spec);
  const double side = spec.box_side_m / r_mean;  // normalised box side
  const double h = 0.5 * spec.radius_range;
  if (side < 2 * (1 + h)) throw std::invalid_argument("build_sample: box too small");
  const PackBox box{side, spec.boundary == PackingBoundary::periodic};
  RelaxParams relax;
  // The nearest image is the only one within the relaxation's neighbour cut-off.
  if (box.periodic && side < 2 * (2 * (1 + h) + relax.skin))
    throw std::invalid_argument("build_sample: a periodic packing needs a box side of at least " +
                                std::to_string(2 * (2 * (1 + h) + relax.skin)) +
                                " mean radii; this one is " + std::to_string(side) +
                                " (use more elements)");
  res.nominal_mean_radius = r_mean;

  std::mt19937_64 rng(spec.seed);
  std::vector<double> rad(n);
  for (double& r : rad) r = (1 - h) + 2 * h * uniform01(rng);
  const double rmax = 1 + h;
  std::vector<Vec3> pos(n, Vec3::Zero());
  const CellGrid grid_shape = box.grid(2 * rmax);
  LinkedCells grid;

  // Step 1: random sequential filling without overlap while free places are found.
  grid.reset(grid_shape, n);
  std::size_t placed = 0, failures = 0;
  const std::size_t fill_report = std::max<std::size_t>(1, n / 20);
  while (placed < n && failures < params.fill_max_failures) {
    const Vec3 p = random_centre(rng, rad[placed], box);
    if (worst_overlap(grid, box, pos, rad, p, rad[placed], 0.0) > 0) {
      ++failures;
      continue;
    }
    failures = 0;
    pos[placed] = p;
    grid.insert(static_cast<Index>(placed), p);
    if (++placed % fill_report == 0) report(progress, "fill", double(placed) / n);
  }
  res.filled = placed;
  report(progress, "fill", 1.0);

  // Step 2: forced insertions in batches (overlaps allowed), each followed by a relaxation.
  relax.periodic = box.periodic;
  relax.threads = params.threads;
  relax.tolerance = params.overlap_tolerance;
  relax.max_iterations = params.batch_relax_iterations;
  const std::size_t batch =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(params.batch_fraction * n)));
  while (placed < n) {
    sort_spatially(pos, rad, placed, side);
    grid.reset(grid_shape, n);
    for (std::size_t k = 0; k < placed; ++k) grid.insert(static_cast<Index>(k), pos[k]);
    const std::size_t end = std::min(n, placed + batch);
    for (; placed < end; ++placed) {
      // Keep the least overlapping of a few random places (the largest hole found).
      const double r = rad[placed];
      double best = std::numeric_limits<double>::infinity();
      Vec3 best_p = Vec3::Zero();
      for (std::size_t c = 0; c < params.insert_candidates; ++c) {
        const Vec3 p = random_centre(rng, r, box);
        const double w = worst_overlap(grid, box, pos, rad, p, r, best);
        if (w < best) {
          best = w;
          best_p = p;
        }
      }
      pos[placed] = best_p;
      grid.insert(static_cast<Index>(placed), best_p);
    }
    ++res.batches;
    report(progress, "insert", double(placed) / n);
    const RelaxResult rr = relax_overlaps(pos, rad, placed, side, relax);
    res.relax_iterations += rr.iterations;
    report(progress, "relax", double(placed) / n);
  }

  // Final relaxation, longer, to the same tolerance.
  sort_spatially(pos, rad, n, side);
  relax.max_iterations = params.final_relax_iterations;
  const RelaxResult fin = relax_overlaps(pos, rad, n, side, relax);
  res.relax_iterations += fin.iterations;
  report(progress, "relax", 1.0);

  // Back to SI; with walls, centres clamped so that every sphere lies inside the box; periodic,
  // the centres lie in the box (the packing is cut along the faces).
  res.position.resize(n);
  res.radius.resize(n);
  const double side_si = spec.box_side_m;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = rad[k] * r_mean;
    const double lo = box.periodic ? 0.0 : r;
    res.radius[k] = r;
    for (int a = 0; a < 3; ++a)
      res.position[k][a] = std::clamp(pos[k][a] * r_mean, lo, side_si - lo);
  }
  res.max_overlap_ratio = fin.max_overlap;
  res.converged = fin.converged;
  return res;
}

}  // namespace dem::builder
