// FIRE minimisation of the overlap energy sum 1/2 k delta^2 of a sphere packing in a box.
#include "thermodem/builder/relaxation.hpp"

#include "thermodem/core/cell_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace dem::builder {
namespace {

// Full (both directions) Verlet neighbour lists, fixed stride: the neighbours of i are
// items[i * stride, i * stride + count[i]), in cell order then id order.
struct NeighbourList {
  std::size_t stride = 24;
  std::vector<Index> count;
  std::vector<Index> items;
  std::vector<Vec3> built_at;  // positions when the list was built

  // Rebuilds the lists of the first n spheres with cut-off r_i + r_j + skin (one pass; the
  // stride grows and the pass is redone if a list overflows). The spheres of one cell share
  // the sequence of candidates of the cells around it, gathered once per cell.
  void build(const std::vector<Vec3>& pos, const std::vector<double>& rad, std::size_t n,
             const PackBox& box, double skin, bool par, int threads) {
    const double rmax = *std::max_element(rad.begin(), rad.begin() + n);
    CellList cells;
    cells.build(box.grid(2 * rmax + skin), pos, n);
    const std::size_t n_cells = cells.grid.size();
    count.assign(n, 0);
    for (;;) {
      items.resize(n * stride);
      Index longest = 0;
#pragma omp parallel reduction(max : longest) if (par) num_threads(threads)
      {
        std::vector<Vec3> cand_pos;
        std::vector<double> cand_rad;
        std::vector<Index> cand_id;
#pragma omp for schedule(static)
        for (std::size_t c = 0; c < n_cells; ++c) {
          if (cells.start[c] == cells.start[c + 1]) continue;
          gather(cells, pos, rad, pos[cells.items[cells.start[c]]], cand_pos, cand_rad, cand_id);
          for (Index k = cells.start[c]; k < cells.start[c + 1]; ++k)
            longest = std::max(longest, list_one(cells.items[k], pos, rad, box, skin, cand_pos,
                                                 cand_rad, cand_id));
        }
      }
      if (longest <= stride) break;
      stride = longest + 8;
    }
    built_at.assign(pos.begin(), pos.begin() + n);
  }

 private:
  // The spheres of the cells around the cell of p, in the order CellList::for_each_near
  // visits them.
  static void gather(const CellList& cells, const std::vector<Vec3>& pos,
                     const std::vector<double>& rad, const Vec3& p, std::vector<Vec3>& cand_pos,
                     std::vector<double>& cand_rad, std::vector<Index>& cand_id) {
    cand_pos.clear();
    cand_rad.clear();
    cand_id.clear();
    cells.for_each_near(p, [&](Index j) {
      cand_pos.push_back(pos[j]);
      cand_rad.push_back(rad[j]);
      cand_id.push_back(j);
    });
  }
  // Writes the list of sphere i from the candidates; returns its length (all of it even when
  // it overflows the stride).
  Index list_one(Index i, const std::vector<Vec3>& pos, const std::vector<double>& rad,
                 const PackBox& box, double skin, const std::vector<Vec3>& cand_pos,
                 const std::vector<double>& cand_rad, const std::vector<Index>& cand_id) {
    Index c = 0;
    Index* out = items.data() + static_cast<std::size_t>(i) * stride;
    const Vec3 xi = pos[i];
    const double ri = rad[i] + skin;
    for (std::size_t k = 0; k < cand_id.size(); ++k) {
      const double cut = ri + cand_rad[k];
      if (box.separation(xi, cand_pos[k]).squaredNorm() < cut * cut && cand_id[k] != i) {
        if (c < stride) out[c] = cand_id[k];
        ++c;
      }
    }
    count[i] = c;
    return c;
  }
};

// Force on sphere i (pairs of its list, then walls); updates the max overlap seen.
inline Vec3 force_on(std::size_t i, const std::vector<Vec3>& pos, const std::vector<double>& rad,
                     const NeighbourList& nl, const PackBox& box, double& max_ov) {
  Vec3 f = Vec3::Zero();
  const Vec3 xi = pos[i];
  const double ri = rad[i];
  const Index* list = nl.items.data() + i * nl.stride;
  for (Index k = 0; k < nl.count[i]; ++k) {
    const Index j = list[k];
    const Vec3 d = box.separation(xi, pos[j]);
    const double s = ri + rad[j];
    const double d2 = d.squaredNorm();
    if (d2 >= s * s) continue;
    const double dist = std::sqrt(d2);
    const double ov = s - dist;
    max_ov = std::max(max_ov, ov);
    if (dist > 1e-12) {
      f += (ov / dist) * d;
    } else {  // coincident centres: push apart along x, by index order
      f[0] += i < j ? -ov : ov;
    }
  }
  if (box.periodic) return f;
  for (int a = 0; a < 3; ++a) {
    const double lo = ri - xi[a];
    const double hi = xi[a] + ri - box.side;
    if (lo > 0) { f[a] += lo; max_ov = std::max(max_ov, lo); }
    if (hi > 0) { f[a] -= hi; max_ov = std::max(max_ov, hi); }
  }
  return f;
}

// Global sums are taken per chunk of kChunk elements (in element order), then over the
// chunks in order, so that they do not depend on the number of threads.
constexpr std::size_t kChunk = 4096;

// Sum of the chunk partial sums, in chunk order.
double ordered_sum(const std::vector<double>& part, std::size_t stride, std::size_t k) {
  double s = 0;
  for (std::size_t c = k; c < part.size(); c += stride) s += part[c];
  return s;
}

}  // namespace

// FIRE 2.0 loop: adapt dt and the mixing factor alpha from the power F.v, semi-implicit Euler.
// Three sweeps per iteration: velocities (+ norms), mixing + positions, forces (+ power).
RelaxResult relax_overlaps(std::vector<Vec3>& pos, const std::vector<double>& rad,
                           std::size_t count, double side, const RelaxParams& params) {
  RelaxResult res;
  const std::size_t n = count;
  if (n == 0) return res;
  constexpr double kFinc = 1.1, kFdec = 0.5, kAlpha0 = 0.1, kFalpha = 0.99;
  constexpr int kDelay = 5;
  const int threads = params.threads > 0 ? params.threads : omp_get_max_threads();
  const bool par = n >= params.parallel_min_elements && threads > 1;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const PackBox box{side, params.periodic};
  const auto chunk_end = [&](std::size_t c) { return std::min(n, (c + 1) * kChunk); };
  NeighbourList nl;
  nl.build(pos, rad, n, box, params.skin, par, threads);
  std::vector<Vec3> v(n, Vec3::Zero()), f(n);
  std::vector<double> part_p(chunks), part_fv(2 * chunks);
  // Forces and max overlap; the power F.v goes to power.
  const auto forces = [&](double& power) {
    double m = 0;
#pragma omp parallel for schedule(static) reduction(max : m) if (par) num_threads(threads)
    for (std::size_t c = 0; c < chunks; ++c) {
      double p = 0;
      for (std::size_t i = c * kChunk; i < chunk_end(c); ++i) {
        f[i] = force_on(i, pos, rad, nl, box, m);
        p += f[i].dot(v[i]);
      }
      part_p[c] = p;
    }
    power = ordered_sum(part_p, 1, 0);
    return m;
  };
  double dt = params.dt_start, alpha = kAlpha0, power = 0;
  const double dt_min = 0.02 * params.dt_start;
  int n_pos = 0;
  res.max_overlap = forces(power);
  const double half_skin2 = 0.25 * params.skin * params.skin;
  double window_start = res.max_overlap;
  for (; res.iterations < params.max_iterations; ++res.iterations) {
    if (res.max_overlap < params.tolerance) break;
    const bool uphill = !(power > 0);
    if (!uphill) {
      if (++n_pos > kDelay) {
        dt = std::min(dt * kFinc, params.dt_max);
        alpha *= kFalpha;
      }
    } else {
      n_pos = 0;
      dt = std::max(dt * kFdec, dt_min);
      alpha = kAlpha0;
    }
    // Uphill: step back half a step and stop. Then the velocity update and the norms.
#pragma omp parallel for schedule(static) if (par) num_threads(threads)
    for (std::size_t c = 0; c < chunks; ++c) {
      double ff = 0, vv = 0;
      for (std::size_t i = c * kChunk; i < chunk_end(c); ++i) {
        if (uphill) {
          pos[i] -= (0.5 * dt) * v[i];
          v[i].setZero();
        }
        v[i] += dt * f[i];
        ff += f[i].squaredNorm();
        vv += v[i].squaredNorm();
      }
      part_fv[2 * c] = ff;
      part_fv[2 * c + 1] = vv;
    }
    const double ff = ordered_sum(part_fv, 2, 0), vv = ordered_sum(part_fv, 2, 1);
    // FIRE mixing v <- (1 - alpha) v + alpha |v| F / |F|, then positions, projected in the box
    // (or brought back into it through the periodic faces).
    const double mix = ff > 0 ? alpha * std::sqrt(vv / ff) : 0.0;
    double max_move2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max_move2) if (par) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = (1 - alpha) * v[i] + mix * f[i];
      pos[i] += dt * v[i];
      if (box.periodic) pos[i] = box.wrap(pos[i]);
      for (int a = 0; a < 3 && !box.periodic; ++a) {
        const double lo = rad[i], hi = side - rad[i];
        if (pos[i][a] < lo || pos[i][a] > hi) {
          pos[i][a] = std::clamp(pos[i][a], lo, hi);
          v[i][a] = 0;
        }
      }
      max_move2 = std::max(max_move2, box.separation(pos[i], nl.built_at[i]).squaredNorm());
    }
    if (max_move2 > half_skin2) nl.build(pos, rad, n, box, params.skin, par, threads);
    res.max_overlap = forces(power);
    // Jammed: the target density cannot be reached without overlap; stop when the max
    // overlap decreased by less than stall_ratio over the last stall_window iterations.
    if ((res.iterations + 1) % params.stall_window == 0) {
      if (res.max_overlap > (1 - params.stall_ratio) * window_start) {
        res.stalled = true;
        ++res.iterations;
        break;
      }
      window_start = res.max_overlap;
    }
  }
  res.converged = res.max_overlap < params.tolerance;
  return res;
}

// Max overlap through a cell list over all pairs and the walls.
double max_overlap(const std::vector<Vec3>& pos, const std::vector<double>& rad,
                   std::size_t count, double side, bool periodic) {
  if (count == 0) return 0;
  const PackBox box{side, periodic};
  NeighbourList nl;
  nl.build(pos, rad, count, box, 0.0, false, 1);
  double m = 0;
  for (std::size_t i = 0; i < count; ++i) force_on(i, pos, rad, nl, box, m);
  return m;
}

}  // namespace dem::builder
