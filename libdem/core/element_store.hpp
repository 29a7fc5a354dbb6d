// Element (discrete element) state as structure of arrays. Index = element id.
#pragma once

#include "core/vec3_array.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// Degrees of freedom whose motion is imposed (the face sets of a tensile test, say).
enum DofMask : std::uint8_t { kFreeDofs = 0, kFixX = 1, kFixY = 2, kFixZ = 4 };

struct ElementStore {
  // Evolving state: everything the next iteration reads.
  Vec3Array position;          // [m]
  Vec3Array velocity;          // [m/s]
  QuatArray orientation;       // unit quaternion, element frame -> lab
  Vec3Array angular_velocity;  // [rad/s], lab frame
  Vec3Array force;             // bond force sum at the current positions [N]
  Vec3Array torque;            // bond torque sum [N m]
  std::vector<std::uint8_t> fixed;  // DofMask bits: imposed translation components

  // Constant per element.
  Vec3Array reference_position; // centre at bonding [m]: the bonds' initial chords
  std::vector<double> mass;     // [kg]
  std::vector<double> inertia;  // rotational inertia of a solid sphere, 2/5 m r^2 [kg m^2]
  std::vector<double> radius;   // [m]
  std::vector<std::uint8_t> phase;  // dem::Phase

  std::size_t size() const { return mass.size(); }

  void resize(std::size_t n) {
    position.resize(n);
    reference_position.resize(n);
    velocity.resize(n);
    orientation.resize_identity(n);
    angular_velocity.resize(n);
    force.resize(n);
    torque.resize(n);
    fixed.assign(n, kFreeDofs);
    mass.assign(n, 0.0);
    inertia.assign(n, 0.0);
    radius.assign(n, 0.0);
    phase.assign(n, 0);
  }
};

}  // namespace dem
