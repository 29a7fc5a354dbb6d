// Bond (cohesive beam) state as structure of arrays, and the buffers of a two-pass evaluation.
// Bonds are sorted by (i, j) with i < j; a bond's index never changes.
#pragma once

#include "thermodem/core/element_store.hpp"
#include "thermodem/core/vec3_array.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace dem {

// Which phases a bond joins (paper section 6). Interface bonds take matrix properties.
enum class BondType : std::uint8_t { matrix = 0, inclusion = 1, interface = 2 };

// What a bond's beam is made of, by class: 0 a matrix beam, 1 an inclusion beam, 2 a series
// interface beam (a matrix half and an inclusion half end to end). A bond's class is its
// material index, plus `interface_offset` (2 with series interface bonds, else 0) when it is an
// interface bond. Derived from the materials and the interface rule; not state.
inline constexpr int kBondClasses = 3;
struct BondClasses {
  // Per class: E [Pa], G [Pa] and R_mu / 2 of the (first) beam, the same of the second half of a
  // series beam (equal to the first for the other classes), the expansion coefficient [1/K], and
  // all ones where the class is a series beam.
  double E_a[kBondClasses] = {}, G_a[kBondClasses] = {}, half_R_a[kBondClasses] = {};
  double E_b[kBondClasses] = {}, G_b[kBondClasses] = {}, half_R_b[kBondClasses] = {};
  double alpha[kBondClasses] = {};
  std::uint64_t series[kBondClasses] = {};
  std::uint8_t interface_offset = 0;

  int class_of(std::uint8_t type, std::uint8_t material) const {
    return material + (type == static_cast<std::uint8_t>(BondType::interface)) * interface_offset;  // no branch
  }
};

// A bond in the softening law of the `softening` failure rule (failure/softening.hpp): the law's
// openings, fixed when it entered, its history, and the factor 1 - d they give. Its force,
// moments, virial and energy are the undamaged beam's times `keep`. Openings are the energy-
// equivalent opening sqrt(2 U / k_axial), U the undamaged beam's elastic energy.
struct SofteningBond {
  Index bond = 0;              // the bond
  Index element = 0;           // the element whose criterion (eq. 14) put it in the law
  double peak_opening_m = 0;   // kappa_0: where d starts to grow
  double final_opening_m = 0;  // delta_f: where d reaches 1
  double max_opening_m = 0;    // kappa: the largest opening since it entered
  double keep = 1;             // 1 - d, derived from the three openings (softening_keep())
};

// A bond's state: what a checkpoint holds and an engine's future depends on.
struct BondState {
  std::vector<Index> i, j;            // end elements, i < j
  std::vector<std::uint8_t> type;     // BondType
  std::vector<std::uint8_t> material; // index into the material table
  std::vector<std::uint8_t> broken;   // 1 once broken; broken bonds carry nothing
  // The bonds in the softening law (none under the paper's rule), sorted by bond, none broken: a
  // bond leaves the list when it breaks (d = 1).
  std::vector<SofteningBond> softening;

  std::size_t size() const { return i.size(); }
};

// Bond b's factor 1 - d: its softening entry's `keep`, or 1.
inline double bond_keep(const BondState& s, std::size_t b) {
  const auto it = std::lower_bound(s.softening.begin(), s.softening.end(), b,
                                   [](const SofteningBond& x, std::size_t v) { return x.bond < v; });
  return it != s.softening.end() && it->bond == b ? it->keep : 1.0;
}

// What the engine derives from the bonds' state, its elements and its materials, once, when it
// is built or restored (derive_bond_geometry(), bond_classes()): never in a checkpoint.
//
// A bond's stiffness and expansion are not kept either: the bond loop derives them, each
// iteration, from its free length, its ends' radii and its class (bond_constants() in
// bonds/bond_loop.hpp), which saves 32 bytes per bond and streams less. Its triad and length at
// bonding are kept: deriving the triad took 7 of the beam law's 15 divisions and 2 of its 4
// square roots, for 32 bytes; deriving the length needed both ends' reference positions, three
// arrays gathered at the j end, for 8 bytes.
//
// A bond's facet area is the face its two elements' cells share in the Voronoi tessellation of
// the centres at bonding, clipped to the sample's box (analysis/voronoi_cells.hpp): the crack
// surface the bond stands for once it breaks (Engine::crack_area_density()).
struct BondGeometry {
  BondClasses classes;                // from the materials and the interface rule
  QuatArray frame0;                   // lab axes -> beam triad at bonding
  std::vector<double> l0;             // length at bonding, |x0_j - x0_i| [m]
  std::vector<double> facet_area;     // Voronoi facet between the ends [m^2] (bond_facet_areas())
  // Under a temperature field (Engine::set_temperature_field()): per bond, the mean of its two
  // ends' temperatures minus T0 [K], the dT of its free length l0 (1 + alpha dT). Empty: every
  // bond takes the one uniform dT its caller gives (bond_offset()).
  std::vector<double> free_dT;
};

// Bond b's free-length offset: its field value, or the uniform `dT` where there is no field.
inline double bond_offset(const BondGeometry& g, std::size_t b, double dT) {
  return g.free_dT.empty() ? dT : g.free_dT[b];
}

// The engine's bonds: their state and what is derived from it. The bonds' forces are not
// stored: the bond pass (bonds/bond_loop.hpp) keeps each block's results in a per-thread
// scratch and sums them into the elements at once. Whoever needs one bond's force evaluates it
// again (bond_result(), the same bits).
struct BondStore : BondState, BondGeometry {
  const BondState& state() const { return *this; }
  BondState& state() { return *this; }
};

// The bond arrays that are state, each described once, in the checkpoints' order (the engine's
// size checks and memory count, both checkpoint encodings, the tests' comparisons).
template <class F>
void for_each_bond_state_array(F&& f) {
  using S = BondState;
  f(StoreArray<S, std::vector<Index>>{"i", &S::i, nullptr});
  f(StoreArray<S, std::vector<Index>>{"j", &S::j, nullptr});
  f(StoreArray<S, std::vector<std::uint8_t>>{"type", &S::type, nullptr});
  f(StoreArray<S, std::vector<std::uint8_t>>{"material", &S::material, nullptr});
  f(StoreArray<S, std::vector<std::uint8_t>>{"broken", &S::broken, nullptr});
}
// The per-bond arrays derived from the state (derive_bond_geometry()), counted in the memory.
template <class F>
void for_each_bond_derived_array(F&& f) {
  using S = BondGeometry;
  f(StoreArray<S, QuatArray>{"frame0", &S::frame0, nullptr});
  f(StoreArray<S, std::vector<double>>{"l0", &S::l0, "m"});
  f(StoreArray<S, std::vector<double>>{"facet_area", &S::facet_area, "m^2"});
  f(StoreArray<S, std::vector<double>>{"free_dT", &S::free_dT, "K"});
}

// Every bond's results of one evaluation, for the two-pass form of the bond loop
// (evaluate_bonds(), gather_bond_forces()): tests, references and whole-sample outputs.
struct BondResults {
  Vec3Array force_j;                  // force on j [N]; the force on i is its opposite
  Vec3Array torque_i, torque_j;       // moments on each end [N m]
  std::vector<double> virial;         // r_ij . f_i, f_i the force on i, tension positive [N m]

  void resize(std::size_t n) {
    force_j.resize(n);
    torque_i.resize(n);
    torque_j.resize(n);
    virial.resize(n);
  }
  std::size_t size() const { return virial.size(); }
};

// Element -> bonds adjacency in CSR form: entries (bond << 1 | side), side 1 when the element
// is the bond's j end, sorted by bond index so that every gather has one fixed order.
struct Adjacency {
  std::vector<std::uint32_t> offset;  // size elements + 1
  std::vector<std::uint32_t> entry;
  // Where the bonds are sorted by their i end (as the builder makes them): the bonds with i == e
  // are [first_bond[e], first_bond[e + 1]) (size elements + 1). Empty otherwise.
  std::vector<std::uint32_t> first_bond;

  static Adjacency build(std::size_t elements, const std::vector<Index>& i,
                         const std::vector<Index>& j);
};

}  // namespace dem
