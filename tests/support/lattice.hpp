// Small hand-made samples for tests: a cubic lattice with face-diagonal bonds, and a pair.
#pragma once

#include "thermodem/core/material.hpp"
#include "thermodem/core/sample_geometry.hpp"
#include "thermodem/engine/engine.hpp"

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

namespace dem::testing {

// nx x ny x nz simple cubic lattice of spacing a (radius a/2), bonded to its 6 nearest and
// 12 face-diagonal neighbours, with the six face sets.
inline SampleGeometry box_lattice(int nx, int ny, int nz, double a) {
  SampleGeometry g;
  const int n[3] = {nx, ny, nz};
  auto id = [ny, nz](int x, int y, int z) { return static_cast<Index>((x * ny + y) * nz + z); };
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z) {
        g.position.emplace_back(a * (x + 0.5), a * (y + 0.5), a * (z + 0.5));
        g.radius.push_back(0.5 * a);
        g.phase.push_back(Phase::matrix);
        const int c[3] = {x, y, z};
        for (int f = 0; f < 3; ++f) {
          if (c[f] == 0) g.faces[2 * f].push_back(id(x, y, z));
          if (c[f] == n[f] - 1) g.faces[2 * f + 1].push_back(id(x, y, z));
        }
      }
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              const int nzero = (dx != 0) + (dy != 0) + (dz != 0);
              if (nzero == 0 || nzero == 3) continue;
              const int X = x + dx, Y = y + dy, Z = z + dz;
              if (X < 0 || Y < 0 || Z < 0 || X >= nx || Y >= ny || Z >= nz) continue;
              const Index i = id(x, y, z), j = id(X, Y, Z);
              if (i < j) g.bonds.push_back({i, j});
            }
  std::sort(g.bonds.begin(), g.bonds.end(),
            [](const BondPair& p, const BondPair& q) { return p.i != q.i ? p.i < q.i : p.j < q.j; });
  g.box_min = Vec3::Zero();
  g.box_max = Vec3(nx * a, ny * a, nz * a);
  return g;
}

// n x n x n: box_lattice(n, n, n, a).
inline SampleGeometry cubic_lattice(int n, double a) { return box_lattice(n, n, n, a); }

// Two elements of radius 5e-5 m, 1e-4 m apart along x, bonded; phases as given.
inline SampleGeometry bonded_pair(Phase a = Phase::matrix, Phase b = Phase::matrix) {
  SampleGeometry g;
  g.position = {Vec3::Zero(), Vec3(1e-4, 0, 0)};
  g.radius = {5e-5, 5e-5};
  g.phase = {a, b};
  g.bonds = {{0, 1}};
  return g;
}

// Glass-like micro parameters (paper Table 3).
inline Material glass() {
  Material m;
  m.name = "glass";
  m.E_mu_Pa = 5.2e12;
  m.R_mu = 0.1;
  m.nu_mu = 0.3;
  m.alpha_mu_per_K = 11.6e-6;
  m.density_kg_per_m3 = 2570;
  return m;
}

// A 6 x 6 x 6 lattice of spacing 1e-4 m, glass (breaking at sigma_f_Pa) around a 2 x 2 x 2
// inclusion four times stiffer with alpha 2e-6 /K, on one thread with local damping 0.3, at
// 723.15 K, its bonding temperature: a cooling cracks it.
inline Engine cracking_inclusion_engine(double sigma_f_Pa) {
  constexpr double a = 1e-4;
  SampleGeometry g = cubic_lattice(6, a);
  for (std::size_t k = 0; k < g.size(); ++k) {
    const Vec3& x = g.position[k];
    if ((x.array() > 2 * a).all() && (x.array() < 4 * a).all()) g.phase[k] = Phase::inclusion;
  }
  Material matrix = glass();
  matrix.sigma_f_mu_Pa = sigma_f_Pa;
  Material inclusion = glass();
  inclusion.name = "inclusion";
  inclusion.E_mu_Pa *= 4;
  inclusion.alpha_mu_per_K = 2e-6;
  EngineSettings s;
  s.integrator.local_damping = 0.3;
  s.threads = 1;
  s.reference_temperature_K = 723.15;
  Engine e(g, {matrix, inclusion}, s);
  e.set_temperature(723.15);
  return e;
}

// A 17^3 lattice (4913 elements, above kParallelMinimum, so every loop splits between threads)
// of glass weak enough (sigma_f 2 MPa) that heating it to 400 K with random velocities (a fixed
// seed) breaks bonds, under `rule` with fracture energy G_f [J/m^2] (0: none).
inline std::unique_ptr<Engine> shaken_lattice(int threads, FailureRule rule = FailureRule::paper, double G_f = 0) {
  static const SampleGeometry g = cubic_lattice(17, 1e-4);
  Material m = glass();
  m.sigma_f_mu_Pa = 2e6;
  m.fracture_energy_J_per_m2 = G_f;
  EngineSettings s;
  s.threads = threads;
  s.failure_rule = rule;
  auto e = std::make_unique<Engine>(g, std::vector<Material>{m}, s);
  std::mt19937_64 rng(17);
  auto u = [&] { return (static_cast<double>(rng() >> 11) * 0x1.0p-53) * 2.0 - 1.0; };
  ElementStore& el = e->mutable_elements();
  for (std::size_t k = 0; k < el.size(); ++k) el.velocity.set(k, 2e-2 * Vec3(u(), u(), u()));
  e->set_temperature(400.0);
  return e;
}

}  // namespace dem::testing
