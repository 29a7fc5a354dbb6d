// Overlap relaxation of a sphere packing in a cubic box (second step of the packing of
// paper section 4.3): a soft linear repulsion between overlapping spheres and with the six
// walls, minimised with FIRE (Bitzek et al. PRL 2006, with the FIRE 2.0 semi-implicit Euler
// integrator of Guenole et al. Comput. Mater. Sci. 2020).
#pragma once

#include "thermodem/core/types.hpp"

#include <cstddef>
#include <vector>

namespace dem::builder {

// Settings of one relaxation. Units are normalised: the mean radius is 1, the box is
// [0, side]^3, masses are 1 and the contact stiffness is 1.
struct RelaxParams {
  double tolerance = 0.01;          // stop when the max overlap (pair or wall) is below this
  std::size_t max_iterations = 5000;
  double skin = 0.5;                // Verlet-list skin
  double dt_start = 0.1;
  double dt_max = 0.4;
  std::size_t stall_window = 1000;  // jamming detection: stop when the max overlap fell by
  double stall_ratio = 0.002;       // less than this fraction over a window of iterations
  std::size_t parallel_min_elements = 50000;  // OpenMP only above this size (below, the
                                              // per-iteration work is too small to share)
  int threads = 0;                  // OpenMP threads of the parallel sweeps (0: the OpenMP default)
  bool periodic = false;            // periodic cube instead of walls
};

struct RelaxResult {
  std::size_t iterations = 0;
  double max_overlap = 0;           // at the end, in units of the mean radius
  bool converged = false;
  bool stalled = false;             // stopped by the jamming detection
};

// Relaxes the first count spheres (pos, rad) in place. Besides the soft wall repulsion,
// every position update is projected into the box, so no sphere ever crosses a wall; in a
// periodic cube there are no walls, pairs interact through the faces by the nearest image and
// a centre leaving through a face comes back through the opposite one. Deterministic and independent of the
// number of OpenMP threads: every force is summed over a neighbour list in a fixed order,
// and global sums are taken over fixed chunks in a fixed order.
RelaxResult relax_overlaps(std::vector<Vec3>& pos, const std::vector<double>& rad,
                           std::size_t count, double side, const RelaxParams& params);

// Largest overlap (pair or wall; pairs through the faces when periodic) of the first count
// spheres, normalised units.
double max_overlap(const std::vector<Vec3>& pos, const std::vector<double>& rad,
                   std::size_t count, double side, bool periodic = false);

}  // namespace dem::builder
