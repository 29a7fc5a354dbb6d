// Uniform cell grids over a box for neighbour searches (the sample builder, the Voronoi cells): a static
// counting-sort cell list and a linked-cell grid that accepts insertions one at a time.
// Neighbour cells are always visited in the same order, so searches are deterministic.
#pragma once

#include "thermodem/core/types.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace dem::builder {

// Geometry of a uniform grid of cubic cells covering the box [lo, lo + cell * n]. A periodic
// grid tiles the cube [lo, lo + side]^3 exactly and its neighbour cells wrap around.
struct CellGrid {
  Vec3 lo = Vec3::Zero();
  double cell = 1.0;
  int n[3] = {1, 1, 1};
  bool periodic = false;

  // A grid over [lo, hi] whose cells are at least min_cell wide (at most 1024 per axis).
  static CellGrid make(const Vec3& lo, const Vec3& hi, double min_cell) {
    CellGrid g;
    g.lo = lo;
    const double span = (hi - lo).maxCoeff();
    const int cells = std::clamp(static_cast<int>(span / min_cell), 1, 1024);
    g.cell = std::max(span / cells, min_cell);
    for (int a = 0; a < 3; ++a)
      g.n[a] = std::clamp(static_cast<int>((hi[a] - lo[a]) / g.cell), 1, 1024);
    return g;
  }
  // A periodic grid over the cube [0, side)^3 with cells at least min_cell wide (at most 1024
  // per axis): side is an exact multiple of the cell, so the cells tile the period.
  static CellGrid make_periodic(double side, double min_cell) {
    CellGrid g;
    g.periodic = true;
    const int cells = std::clamp(static_cast<int>(side / min_cell), 1, 1024);
    g.cell = side / cells;
    for (int a = 0; a < 3; ++a) g.n[a] = cells;
    return g;
  }
  // Number of cells.
  std::size_t size() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  // Cell coordinate along axis a of the coordinate v (clamped to the grid).
  int coord(double v, int a) const {
    const double u = (v - lo[a]) / cell;
    return u <= 0 ? 0 : std::min(static_cast<int>(u), n[a] - 1);
  }
  // Linear index of the cell (cx, cy, cz).
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx;
  }
  // Linear index of the cell holding p.
  std::size_t cell_of(const Vec3& p) const {
    return index(coord(p[0], 0), coord(p[1], 1), coord(p[2], 2));
  }
  // Calls f(cell index) for the (up to 27) cells around the cell of p, in a fixed order; on a
  // periodic grid each distinct cell once (an axis of fewer than 3 cells is visited whole).
  template <class F>
  void for_each_neighbour_cell(const Vec3& p, F&& f) const {
    const int c[3] = {coord(p[0], 0), coord(p[1], 1), coord(p[2], 2)};
    if (periodic) {
      int cand[3][3], count[3];
      for (int a = 0; a < 3; ++a) {
        count[a] = std::min(n[a], 3);
        for (int k = 0; k < count[a]; ++k)
          cand[a][k] = n[a] < 3 ? k : (c[a] + k - 1 + n[a]) % n[a];
      }
      for (int z = 0; z < count[2]; ++z)
        for (int y = 0; y < count[1]; ++y)
          for (int x = 0; x < count[0]; ++x) f(index(cand[0][x], cand[1][y], cand[2][z]));
      return;
    }
    for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, n[2] - 1); ++z)
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, n[1] - 1); ++y)
        for (int x = std::max(c[0] - 1, 0); x <= std::min(c[0] + 1, n[0] - 1); ++x)
          f(index(x, y, z));
  }
};

// The packing's cube [0, side]^3: six walls, or periodic (a sphere near one face sees the
// spheres near the opposite face as neighbours).
struct PackBox {
  double side = 1.0;
  bool periodic = false;

  // The grid for neighbour searches up to min_cell.
  CellGrid grid(double min_cell) const {
    return periodic ? CellGrid::make_periodic(side, min_cell)
                    : CellGrid::make(Vec3::Zero(), Vec3::Constant(side), min_cell);
  }
  // a - b, by the nearest periodic image when periodic, for a and b in the cube (then
  // |a - b| < side, and one shift by side is enough). Comparisons, not std::round or
  // std::floor: those are library calls on baseline x86-64, and this is the packer's
  // innermost operation.
  Vec3 separation(const Vec3& a, const Vec3& b) const {
    Vec3 d = a - b;
    if (periodic)
      for (int k = 0; k < 3; ++k) {
        if (d[k] > 0.5 * side) d[k] -= side;
        else if (d[k] < -0.5 * side) d[k] += side;
      }
    return d;
  }
  // p brought back into [0, side) when periodic (p at most one side outside), unchanged
  // otherwise.
  Vec3 wrap(Vec3 p) const {
    if (periodic)
      for (int k = 0; k < 3; ++k) {
        if (p[k] < 0) p[k] += side;
        else if (p[k] >= side) p[k] -= side;
        if (!(p[k] < side)) p[k] = 0;  // -tiny + side rounds to side
      }
    return p;
  }
};

// Static cell list: items holds point ids sorted by cell (stable), cell c owns
// items[start[c], start[c + 1]).
struct CellList {
  CellGrid grid;
  std::vector<Index> start;
  std::vector<Index> items;

  // Counting sort of the first count points into the cells of g.
  void build(const CellGrid& g, const std::vector<Vec3>& pos, std::size_t count) {
    grid = g;
    start.assign(g.size() + 1, 0);
    std::vector<std::size_t> cell(count);
    for (std::size_t i = 0; i < count; ++i) {
      cell[i] = g.cell_of(pos[i]);
      ++start[cell[i] + 1];
    }
    for (std::size_t c = 0; c < g.size(); ++c) start[c + 1] += start[c];
    items.resize(count);
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < count; ++i) items[fill[cell[i]]++] = static_cast<Index>(i);
  }
  // Calls f(j) for every point j in the cells around p.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    grid.for_each_neighbour_cell(p, [&](std::size_t c) {
      for (Index k = start[c]; k < start[c + 1]; ++k) f(items[k]);
    });
  }
};

// Linked-cell grid that accepts points one at a time (random sequential filling).
struct LinkedCells {
  static constexpr Index kNone = std::numeric_limits<Index>::max();
  CellGrid grid;
  std::vector<Index> head;
  std::vector<Index> next;

  // Empties the grid; point ids must stay below capacity.
  void reset(const CellGrid& g, std::size_t capacity) {
    grid = g;
    head.assign(g.size(), kNone);
    next.assign(capacity, kNone);
  }
  // Adds point i at position p.
  void insert(Index i, const Vec3& p) {
    const std::size_t c = grid.cell_of(p);
    next[i] = head[c];
    head[c] = i;
  }
  // Calls f(j) for every point j in the cells around p; stops early when f returns false.
  template <class F>
  void for_each_near(const Vec3& p, F&& f) const {
    bool go = true;
    grid.for_each_neighbour_cell(p, [&](std::size_t c) {
      for (Index j = head[c]; go && j != kNone; j = next[j]) go = f(j);
    });
  }
};

}  // namespace dem::builder
