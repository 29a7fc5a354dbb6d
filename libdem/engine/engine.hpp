// The engine: owns a bonded sample's state and advances it one DEM iteration at a time.
// It knows nothing of files, YAML or FMI.
#pragma once

#include "core/bond_store.hpp"
#include "core/element_store.hpp"
#include "core/material.hpp"
#include "core/sample_geometry.hpp"
#include "integrator/critical_time_step.hpp"
#include "integrator/integrator.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace dem {

struct EngineSettings {
  IntegratorSettings integrator;       // time_step_s <= 0: use the critical time step
  double safety_factor_k = 2.0 * M_PI; // eq. (10)
  double reference_temperature_K = 293.15;  // T0: temperature at bonding
  int threads = 0;                     // 0: OpenMP's default
};

class Engine {
 public:
  // materials[p] is the material of phase p (0 matrix, 1 inclusion). Throws
  // std::invalid_argument for inconsistent input or a time step above the critical one.
  Engine(const SampleGeometry& sample, std::vector<Material> materials,
         const EngineSettings& settings);

  // Advances n iterations: integrate, evaluate bonds, gather, finish the step.
  void iterate(std::size_t n = 1);

  // Homogeneous temperature [K]; beam free lengths follow on the next force evaluation.
  void set_temperature(double kelvin) { temperature_K_ = kelvin; }
  double temperature() const { return temperature_K_; }
  double reference_temperature() const { return settings_.reference_temperature_K; }

  // Imposes velocity v [m/s] on component `axis` of every element of `face`.
  void impose_face_velocity(Face face, int axis, double v);
  // Frees every imposed component (velocities are kept).
  void release_constraints();

  std::uint64_t iteration() const { return iteration_; }
  double time_step() const { return settings_.integrator.time_step_s; }
  const CriticalTimeStep& critical() const { return critical_; }
  int threads() const { return threads_; }

  const ElementStore& elements() const { return el_; }
  const BondStore& bonds() const { return bonds_; }
  const std::array<std::vector<Index>, kFaceCount>& faces() const { return faces_; }
  const std::vector<Material>& materials() const { return materials_; }
  Vec3 box_min() const { return box_min_; }
  Vec3 box_max() const { return box_max_; }

  double kinetic_energy() const;  // translational + rotational [J]
  double elastic_energy() const;  // of the intact bonds [J]
  // Recomputes bond forces and the element sums at the current state (no time advance).
  void refresh_forces();

  // Mutable access for tests and set-up code (initial velocities, perturbations).
  ElementStore& mutable_elements() { return el_; }

 private:
  void init_elements(const SampleGeometry& sample);
  void init_bonds(const SampleGeometry& sample);

  EngineSettings settings_;
  std::vector<Material> materials_;
  ElementStore el_;
  BondStore bonds_;
  Adjacency adjacency_;
  std::array<std::vector<Index>, kFaceCount> faces_;
  Vec3 box_min_, box_max_;
  CriticalTimeStep critical_;
  double temperature_K_ = 0;
  std::uint64_t iteration_ = 0;
  int threads_ = 1;
};

}  // namespace dem
