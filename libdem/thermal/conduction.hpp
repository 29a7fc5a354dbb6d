// Heat conduction through the bond network: a temperature per element, a conductance per bond,
// a heat capacity per element and conditions on the six box faces (docs/thermal.md).
//
// The network is the finite-volume (Voronoi) discretisation of k lap T: element i stands for
// its Voronoi cell, a bond for the facet A_b its two cells share (BondGeometry::facet_area), so
//   G_b = A_b / L_b * 2 k_i k_j / (k_i + k_j),   L_b = l0, the centres' distance at bonding:
// the two half-cells in series (the mechanics' series interface rule, 2 a b / (a + b)); k_i the
// conductivity of element i's phase. For a linear field g.x the facet area vectors A_b n_b of a
// closed cell add up to 0, so every interior cell's net inflow vanishes: a one-phase network
// carries the linear field exactly, with conductivity k (the beam's section pi r^2 carries no
// such identity; its share of the cell depends on R_mu and on the packing). A broken bond keeps
// `broken_conductance_fraction` of G_b; radiation across a crack is not modelled.
//
// Heat capacity C_i = density c_p Omega_i, Omega_i the engine's element volume (sphere volume /
// solid fraction), so the capacities add up to rho c_p V for one phase.
//
// A box face exchanges heat with an element through its cell's face on that box face (area a_i,
// Engine::box_face_shares(), from the same cells as the facet areas: the shares tile the box
// face) and the half cell between its centre and the plane (distance d_i): conductance
// a_i / (1/h + d_i / k_i) towards T_inf (convection), a_i k_i / d_i towards the imposed
// temperature (h infinite), or an imposed inflow q a_i (flux).
#pragma once

#include "thermodem/analysis/voronoi_cells.hpp"
#include "thermodem/core/types.hpp"
#include "thermodem/engine/engine.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace dem {

enum class FaceCondition : std::uint8_t { adiabatic = 0, temperature = 1, flux = 2, convection = 3 };
inline constexpr const char* kFaceConditionNames[] = {"adiabatic", "temperature", "flux", "convection"};

struct FaceBoundary {
  FaceCondition kind = FaceCondition::adiabatic;
  double T_K = 0;              // temperature: the face's temperature; convection: T_inf [K]
  double q_W_per_m2 = 0;       // flux: the heat flux into the sample [W/m^2]
  double h_W_per_m2_K = 0;     // convection: the heat transfer coefficient [W/(m^2 K)]
};

enum class ThermalScheme : std::uint8_t { explicit_euler = 0, implicit_euler = 1 };
inline constexpr const char* kThermalSchemeNames[] = {"explicit", "implicit"};

struct ThermalSettings {
  std::array<FaceBoundary, kFaceCount> faces{};  // by dem::Face; adiabatic by default
  double broken_conductance_fraction = 0;         // what a broken bond keeps of its conductance
  double explicit_safety = 0.9;                   // explicit_time_step() over stable_time_step(), in (0, 1]
  ThermalScheme scheme = ThermalScheme::implicit_euler;
  double solver_tolerance = 1e-13;                // implicit: CG's relative residual
};

// One element's exchange with a box face.
struct FaceTerm {
  Index element = 0;
  double area_m2 = 0;            // a_i, its cell's face on the box face
  double conductance_W_per_K = 0;  // to the face's temperature (0 for flux and adiabatic faces)
  double half_cell_m2_K_per_W = 0; // the half cell's resistance times area, d_i / k_i (inf for k_i = 0)
};

class ThermalNetwork {
 public:
  // From the engine's bonds (ends, facet areas, lengths at bonding, broken flags as they are
  // now), its elements' phases and volumes and its materials. Throws std::invalid_argument for a
  // material without a positive density x c_p, a negative conductivity or a bad face condition.
  ThermalNetwork(const Engine& engine, const ThermalSettings& settings, int threads = 1);
  ~ThermalNetwork();
  ThermalNetwork(ThermalNetwork&&) noexcept;
  ThermalNetwork& operator=(ThermalNetwork&&) noexcept;

  std::size_t size() const { return capacity_.size(); }
  const ThermalSettings& settings() const { return settings_; }
  const std::vector<double>& capacity() const { return capacity_; }     // C_i [J/K]
  double total_capacity() const;                                        // sum C_i [J/K]
  const std::vector<double>& conductance() const { return conductance_; }  // intact G_b [W/K]
  const std::vector<FaceTerm>& face_terms(Face f) const { return face_[static_cast<int>(f)]; }
  // The box face's area as its elements' shares add it up [m^2].
  double face_area(Face f) const;

  // Face f's condition from now on (a schedule's h and T_inf): its elements' conductances, the
  // sources and the stable step follow. Throws std::invalid_argument for a bad condition.
  void set_face(Face f, const FaceBoundary& condition);
  // Marks the bonds broken as `broken` says (the engine's BondState::broken); the next step
  // conducts through them with broken_conductance_fraction, under the new stable step.
  void update_broken(const std::vector<std::uint8_t>& broken);
  // The heat flowing into each element at temperatures T [W]: through its bonds and its faces.
  void heat_inflow(const std::vector<double>& T, std::vector<double>& out) const;
  // min_i C_i / (sum of element i's conductances): forward Euler is stable (and keeps every new
  // temperature a weighted mean of the old ones) at steps up to it [s]. Set with the broken flags.
  double stable_time_step() const { return stable_dt_; }
  // explicit_safety x stable_time_step() [s].
  double explicit_time_step() const { return settings_.explicit_safety * stable_time_step(); }
  // One step of dt [s] with the settings' scheme. Explicit: throws std::invalid_argument for dt
  // above stable_time_step(). Implicit: backward Euler, (C/dt + L) dT = heat_inflow(T), by CG
  // (the matrix kept while dt, the broken flags and the faces stay). Not for concurrent calls
  // on one network (it keeps its scratch and that matrix).
  void step(std::vector<double>& T, double dt) const;
  // step() on the engine's own temperature field, in place (Engine::update_temperature_field():
  // no copy); the bonds' free lengths follow. Throws std::logic_error in the uniform mode.
  void step(Engine& engine, double dt) const;
  // The steady field (heat_inflow(T) = 0) by CG, from T as the first guess. Needs a face with a
  // temperature or convection condition (otherwise the steady field is not unique).
  void solve_steady(std::vector<double>& T) const;

  double heat_content(const std::vector<double>& T) const;    // sum C_i T_i [J]
  // The heat flowing into the sample through face f at temperatures T [W].
  double face_heat_rate(Face f, const std::vector<double>& T) const;

 private:
  struct Implicit;  // the implicit step's matrix and CG, kept for its dt (conduction.cpp)
  // Per element the sum of its bonds' G (T_other - T_e), in CSR (bond) order, plus its faces'
  // source - diagonal T_e; with dt > 0, T_e + dt inflow / C_e instead (the explicit step).
  void inflow(const std::vector<double>& T, double dt, std::vector<double>& out) const;
  void explicit_step(std::vector<double>& T, double dt) const;
  // face_diagonal_ and face_source_ from the faces' terms and conditions, then the stable step.
  void sum_faces();
  void implicit_step(std::vector<double>& T, double dt) const;
  void solve(const std::vector<double>& T, double inv_dt, std::vector<double>& dT) const;

  ThermalSettings settings_;
  std::vector<Index> i_, j_;
  std::vector<double> conductance_;      // intact G_b
  std::vector<double> active_;           // G_b as conducted now (broken scaled)
  std::vector<double> capacity_;
  std::vector<double> face_diagonal_;    // per element: the sum of its face conductances [W/K]
  std::vector<double> face_source_;      // per element: sum of G T_face + q a [W]
  double stable_dt_ = 0;                  // stable_time_step()
  std::array<std::vector<FaceTerm>, kFaceCount> face_;
  // The bonds' conductances by element in sliced ELLPACK order: the elements in lanes (lane_),
  // by decreasing bond count within each window of kWindow elements; chunks of kLanes
  // consecutive lanes, chunk c's slots [slot_start_[c], slot_start_[c + 1]) as rows of kLanes (as
  // many as its elements' most bonds), row k holding each lane's element's k-th bond in CSR
  // order (a padding slot: the element itself, G 0), so that a vector lane sums one element's
  // bonds in their order: the bits of the element-by-element loop. The sort leaves few padding
  // slots, which the loop would stream for nothing.
  static constexpr std::size_t kLanes = 8, kWindow = 256;
  std::vector<Index> lane_;               // the element of each lane (size: chunks x kLanes)
  std::vector<std::uint32_t> slot_start_;
  std::vector<Index> slot_neighbour_;
  std::vector<std::uint32_t> slot_bond_;  // the bond of a slot (kPadding: none)
  std::vector<double> slot_g_;            // active_ by slot
  mutable std::vector<double> scratch_;   // the explicit step's new field
  mutable std::unique_ptr<Implicit> implicit_;
  mutable ThreadTeam team_;
  int threads_ = 1;
};

}  // namespace dem
