// Bond (cohesive beam) state and per-bond result buffers, as structure of arrays.
// Bonds are sorted by (i, j) with i < j; a bond's index never changes.
#pragma once

#include "core/vec3_array.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// Which phases a bond joins (paper section 6). Interface bonds take matrix properties.
enum class BondType : std::uint8_t { matrix = 0, inclusion = 1, interface = 2 };

struct BondStore {
  std::vector<Index> i, j;            // end elements, i < j
  std::vector<std::uint8_t> type;     // BondType
  std::vector<std::uint8_t> material; // index into the material table
  std::vector<std::uint8_t> broken;   // 1 once broken; broken bonds carry nothing

  // Constant per bond, set at bonding.
  std::vector<double> l0;             // free length at the reference temperature [m]
  std::vector<double> alpha;          // free-length expansion coefficient [1/K]
  std::vector<double> k_axial;        // E S / l0 [N/m]
  std::vector<double> k_bend;         // E I / l0 [N m]
  std::vector<double> k_twist;        // G J / l0 [N m]
  QuatArray frame0;                   // lab axes -> beam triad (e0, f0, g0) at bonding

  // Results of the last force evaluation (per-bond buffers, gathered in a fixed order).
  Vec3Array force_j;                  // force on j [N]; the force on i is its opposite
  Vec3Array torque_i, torque_j;       // moments on each end [N m]
  std::vector<double> virial;         // r_ij . f_i, f_i the force on i, tension positive [N m]

  std::size_t size() const { return i.size(); }
};

// Element -> bonds adjacency in CSR form: entries (bond << 1 | side), side 1 when the element
// is the bond's j end, sorted by bond index so that every gather has one fixed order.
struct Adjacency {
  std::vector<std::uint32_t> offset;  // size elements + 1
  std::vector<std::uint32_t> entry;

  static Adjacency build(std::size_t elements, const std::vector<Index>& i,
                         const std::vector<Index>& j);
};

}  // namespace dem
