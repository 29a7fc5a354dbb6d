// The engine: owns a bonded sample's state and advances it one DEM iteration at a time.
// It knows nothing of files, YAML or FMI.
#pragma once

#include "thermodem/analysis/voronoi_cells.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"
#include "thermodem/core/material.hpp"
#include "thermodem/core/sample_geometry.hpp"
#include "thermodem/core/team_sizer.hpp"
#include "thermodem/core/thread_team.hpp"
#include "thermodem/failure/failure.hpp"
#include "thermodem/failure/failure_rule.hpp"
#include "thermodem/failure/nonlocal_stress.hpp"
#include "thermodem/failure/softening.hpp"
#include "thermodem/integrator/critical_time_step.hpp"
#include "thermodem/integrator/integrator.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dem {

// Properties of a bond between the phases. `series`, the default, joins a matrix half-beam and
// an inclusion half-beam end to end: each stiffness is the series combination 2 a b / (a + b)
// and alpha the mean of the two. `matrix` gives it the matrix's properties, as the paper
// (section 6) does; at the resolutions a study can afford it puts the undamaged E_M below the
// Hashin-Shtrikman lower bound (docs/paper-reproduction.md, "The interface rule"). Either way
// the bond breaks with its matrix element.
enum class InterfaceBonds : std::uint8_t { matrix = 0, series = 1 };
inline constexpr const char* kInterfaceBondsNames[] = {"matrix", "series"};  // by value, as in scenarios

struct EngineSettings {
  IntegratorSettings integrator;       // time_step_s <= 0: use the critical time step
  double safety_factor_k = 2.0 * kPi; // eq. (10)
  double reference_temperature_K = 293.15;  // T0: temperature at bonding
  int threads = 0;                     // at most this many (0: all CPUs), sized by measurement (Engine::set_threads)
  InterfaceBonds interface_bonds = InterfaceBonds::series;
  FailureRule failure_rule = FailureRule::paper;  // failure/failure_rule.hpp
  double nonlocal_radius_m = 0;  // l of the nonlocal rule (failure/nonlocal_stress.hpp), > 0 with it
};

// Everything an engine's future depends on: an engine rebuilt from it continues bit for bit.
// Bond forces are not part of it (no array holds them); the element force and torque sums are.
struct EngineState {
  EngineSettings settings;  // time_step_s as in use
  std::vector<Material> materials;
  ElementStore elements;
  BondState bonds;                     // the bonds' geometry is derived again on restore
  std::array<std::vector<Index>, kFaceCount> faces;
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  double temperature_K = 0;
  // A temperature per element [K] (Engine::set_temperature_field()), or empty: the uniform
  // temperature_K (under a field, its volume-weighted mean).
  std::vector<double> temperature_field_K;
  std::uint64_t iteration = 0;
  bool breaking = true;
  std::vector<BreakEvent> break_log;
};

// Wall time spent in each part of Engine::iterate() [s], accumulated while a timer is set (for
// `thermodem bench`; no effect on results).
struct IterationPhases {
  double predict_s = 0;  // integrate_predict: first half kick and drift
  double forces_s = 0;   // the bond pass: every beam, then each element's sums
  double failure_s = 0;  // the failure check (and the breaks)
  double correct_s = 0;  // integrate_correct: second half kick
};

class Engine {
 public:
  // materials[p] is the material of phase p (0 matrix, 1 inclusion). Throws
  // std::invalid_argument for inconsistent input or a time step above the critical one.
  Engine(const SampleGeometry& sample, std::vector<Material> materials,
         const EngineSettings& settings);

  // Rebuilds an engine from a state (a checkpoint); `threads` > 0 overrides the stored count.
  // Throws std::invalid_argument for an inconsistent state.
  explicit Engine(EngineState state, int threads = 0);
  // A copy of the full state.
  EngineState state() const;

  // Advances n iterations: integrate, evaluate bonds, gather, finish the step.
  void iterate(std::size_t n = 1);
  // From now on, adds iterate()'s wall time per part to *phases (nullptr: no timing).
  void set_phase_timer(IterationPhases* phases) { phases_ = phases; }

  // Homogeneous temperature [K]; beam free lengths follow on the next force evaluation. Ends a
  // temperature field.
  void set_temperature(double kelvin);
  double temperature() const { return temperature_K_; }
  // A temperature per element [K] (size: the elements): each bond's free length follows the
  // mean of its two ends' temperatures, l0 (1 + alpha (T_i + T_j) / 2 - T0)), on the next force
  // evaluation. temperature() becomes the field's mean weighted by the element volumes Omega_i
  // (for one phase, the capacity-weighted mean: heat content / heat capacity). A field equal to T
  // everywhere gives the forces of set_temperature(T) bit for bit. Throws std::invalid_argument
  // for a wrong size or a temperature that is not finite.
  void set_temperature_field(std::vector<double> kelvin);
  // Lets `update` set the field's values in place, on the engine's own array (the conduction's
  // step, ThermalNetwork::step(Engine&, dt): no copy); the bonds' free lengths and temperature()
  // follow as with set_temperature_field(), from the new values alone. Throws std::logic_error
  // in the uniform mode, and std::invalid_argument where `update` changed the field's size or
  // left a value that is not finite, after ending the field (the uniform temperature() it had).
  template <class Update>
  void update_temperature_field(Update&& update) {
    if (temperature_field_K_.empty()) throw std::logic_error("engine: no temperature field to update");
    update(temperature_field_K_);
    field_updated();
  }
  // The field (empty in the uniform mode).
  const std::vector<double>& temperature_field() const { return temperature_field_K_; }
  // The largest |T - T0| over the elements (the uniform one's without a field) [K].
  double max_temperature_offset() const;
  double reference_temperature() const { return settings_.reference_temperature_K; }

  // Imposes velocity v [m/s] on component `axis` of every element of `face`.
  void impose_face_velocity(Face face, int axis, double v);
  // Frees every imposed component (velocities are kept).
  void release_constraints();

  // Failure (section 4.5): on by default for materials with a finite sigma_f_mu; a frozen
  // sample (breaking off) behaves as if every sigma_f were infinite.
  void set_breaking(bool enabled) { breaking_ = enabled; }
  bool breaking() const { return breaking_; }
  FailureRule failure_rule() const { return settings_.failure_rule; }
  // The nonlocal rule's neighbour lists and counters (empty under another rule).
  const NonlocalStress& nonlocal_stress() const { return nonlocal_; }
  std::size_t broken_bonds() const { return broken_count_; }
  // Bonds in the softening law (failure/softening.hpp): entered, not yet broken (0 under the
  // paper's rule).
  std::size_t softening_bonds() const { return bonds_.softening.size(); }
  // The crack surface per volume S_c [1/m]: the broken bonds' facet areas (BondGeometry) over the
  // box's volume (0 for a box of no volume). The areas are summed exactly, as whole multiples of
  // a power of two 2^-62 of their total (crack_quantum()), so the sum does not depend on the
  // order the bonds broke in: a restored engine, which sums its broken bonds in bond order, has
  // the same bits as the one that broke them, and each break adds one integer.
  double crack_area_density() const;
  // The crack surface per volume the dissipated fracture energy stands for, S_G [1/m]: S_c plus,
  // for each bond in the softening law, its facet area times the share of its G_f A dissipated
  // so far (softening_dissipated_share()), over the box's volume. It is the energy the law has
  // dissipated, each bond's over its own G_f, as an area: a crack band's crack. Equal to S_c
  // where no bond softens (the paper's and the nonlocal rules). Summed in the list's (bond)
  // order, so its bits do not depend on the threads or on a restart.
  double dissipated_crack_area_density() const;
  // The quantum [m^2] and a bond's area in quanta (its facet area rounded to the nearest).
  double crack_quantum() const { return crack_quantum_m2_; }
  std::int64_t crack_quanta(std::size_t bond) const;
  const std::vector<BreakEvent>& break_log() const { return break_log_; }
  // Omega_i of eq. (13): sphere volume / solid fraction [m^3].
  double element_volume(Index e) const { return volume_[e]; }
  // Element e's hydrostatic stress over its phase's sigma_f_mu in the last force evaluation:
  // the quantity eq. (14) tests (it breaks at >= 1; 0 where the phase cannot break).
  double threshold_ratio(Index e) const { return virial_sum_[e] / virial_limit_[e]; }
  // Applies the failure rule to the last force evaluation, as iterate() does after its bond
  // pass (every element at or over its threshold, directions from the same state), without
  // advancing: for a static solver that brings the sample to its thresholds. Returns the
  // bonds broken.
  std::size_t apply_failure();
  // Equivalent Cauchy stress of element e (eq. 13) [Pa]: its intact bonds at the current
  // positions and the temperature of the last force evaluation.
  Mat3 element_stress(Index e) const;
  // T - T0 of the last force evaluation [K]: the dT at which bond_result() gives the bond
  // forces behind the current element sums.
  double evaluated_temperature_offset() const { return evaluated_dT_; }

  std::uint64_t iteration() const { return iteration_; }
  double time_step() const { return settings_.integrator.time_step_s; }
  double local_damping() const { return settings_.integrator.local_damping; }
  const CriticalTimeStep& critical() const { return critical_; }
  // The threads the next iteration runs on: the size the team's TeamSizer chose, or the
  // pinned one (it changes no result).
  int threads() const { return sizer_.size(); }
  // At most `threads` threads (> 0), or at most all CPUs (0: omp_get_max_threads()); within
  // that bound, as many as measure fastest (TeamSizer: 1, 2, 4, ... and the bound), so that
  // where other processes hold the cores fewer threads run than asked. 1: one thread.
  // This is what a scenario's `threads`, `--threads`, the FMU's and Python's `threads` mean.
  // Changes no result.
  void set_threads(int threads);
  // Exactly `threads` (> 0) threads, not measured (benchmarks of a given team size, tests).
  // Changes no result.
  void pin_threads(int threads);
  // The count last given to set_threads() or pin_threads() (0: all CPUs).
  int requested_threads() const { return requested_threads_; }
  const TeamSizer& team_sizer() const { return sizer_; }
  // Bytes the engine's arrays hold (capacities: elements, bonds, adjacency, the bond pass's
  // plan and scratch, failure scratch, break log), for memory-per-element figures.
  std::size_t memory_bytes() const;

  const ElementStore& elements() const { return el_; }
  const BondStore& bonds() const { return bonds_; }
  const std::array<std::vector<Index>, kFaceCount>& faces() const { return faces_; }
  // Each box face's shares among the elements' Voronoi cells (VoronoiMeasures::box_face), from
  // the cells that give the bonds' facet areas: derived once, when the engine is built or restored.
  const std::array<std::vector<BoxFaceShare>, kFaceCount>& box_face_shares() const { return box_face_shares_; }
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
  void init_failure();
  // The bonds' facet areas (derived, like the rest of BondGeometry; needs the adjacency) and
  // the box faces' shares, from one computation of the cells (voronoi_measures()).
  void init_facets();
  // crack_quanta_ from the broken flags.
  void sum_crack_area();
  // bonds_.free_dT and temperature_K_ from temperature_field_K_ (nothing without a field).
  void derive_free_offsets();
  // After update_temperature_field()'s update: checks the field, then derive_free_offsets().
  void field_updated();
  // Applies the failure criterion to the last force evaluation; breaks bonds (or, under the
  // softening rule, puts them in the law and updates it).
  void check_failure();
  // Throws std::invalid_argument where the failure rule lacks a material value.
  void check_failure_rule() const;

  EngineSettings settings_;
  std::vector<Material> materials_;
  ElementStore el_;
  BondStore bonds_;
  Adjacency adjacency_;
  BondPass pass_;                       // not state: the bond pass's plan and scratch
  double evaluated_dT_ = 0;             // T - T0 of the last force evaluation [K]
  std::vector<double> volume_;          // Omega_i [m^3]
  double total_volume_ = 0;             // sum Omega_i in element order [m^3]
  std::vector<double> virial_limit_;    // 6 Omega_i sigma_f_i: eq. (14) as sum r.f >= limit [N m]
  std::vector<double> virial_sum_;      // per element, from the last gather [N m]
  std::vector<Index> triggered_;        // scratch, reserved once
  std::vector<Vec3> directions_;        // scratch, reserved once
  NonlocalStress nonlocal_;             // not state: the nonlocal rule's lists (from the reference positions)
  SofteningScratch softening_scratch_;  // not state: the softening rule's per-bond scratch
  std::vector<BreakEvent> break_log_;
  std::size_t broken_count_ = 0;
  double crack_quantum_m2_ = 1;         // derived: a power of two, at most 2^-62 of all facet areas
  std::int64_t crack_quanta_ = 0;       // derived: the broken bonds' facet areas in quanta
  bool breaking_ = true;
  bool any_breakable_ = false;
  std::array<std::vector<Index>, kFaceCount> faces_;
  std::array<std::vector<BoxFaceShare>, kFaceCount> box_face_shares_;  // derived (init_facets())
  Vec3 box_min_, box_max_;
  CriticalTimeStep critical_;
  double temperature_K_ = 0;
  std::vector<double> temperature_field_K_;  // empty: uniform (bonds_.free_dT follows it)
  std::uint64_t iteration_ = 0;
  int requested_threads_ = 0;          // not state: set_threads()'s or pin_threads()'s argument
  TeamSizer sizer_;                    // not state: the team's size
  ThreadTeam team_;                    // not state: the threads of the parallel loops
  IterationPhases* phases_ = nullptr;  // not state: a measurement's accumulator
};

}  // namespace dem
