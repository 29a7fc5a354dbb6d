// Element (discrete element) state as structure of arrays. Index = element id.
#pragma once

#include "thermodem/core/vec3_array.hpp"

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
  // Every array to n elements: zeros, identity orientations, no fixed degree of freedom.
  void resize(std::size_t n);
};

// One array of a store: its name (the checkpoints' dataset, FORMAT.md), the member, its unit
// (null: a flag, an index or dimensionless).
template <class Store, class A>
struct StoreArray {
  const char* name;
  A Store::*member;
  const char* unit;
};

// The element arrays, each described once, in the checkpoints' order: f(StoreArray) for each.
// Resizing, the engine's size checks and memory count, both checkpoint encodings (HDF5 and the
// state buffer) and the tests' comparisons take their list from here.
template <class F>
void for_each_element_array(F&& f) {
  using S = ElementStore;
  f(StoreArray<S, Vec3Array>{"position", &S::position, "m"});
  f(StoreArray<S, Vec3Array>{"reference_position", &S::reference_position, "m"});
  f(StoreArray<S, Vec3Array>{"velocity", &S::velocity, "m/s"});
  f(StoreArray<S, QuatArray>{"orientation", &S::orientation, nullptr});
  f(StoreArray<S, Vec3Array>{"angular_velocity", &S::angular_velocity, "rad/s"});
  f(StoreArray<S, Vec3Array>{"force", &S::force, "N"});
  f(StoreArray<S, Vec3Array>{"torque", &S::torque, "N m"});
  f(StoreArray<S, std::vector<std::uint8_t>>{"fixed", &S::fixed, nullptr});
  f(StoreArray<S, std::vector<double>>{"mass", &S::mass, "kg"});
  f(StoreArray<S, std::vector<double>>{"inertia", &S::inertia, "kg m^2"});
  f(StoreArray<S, std::vector<double>>{"radius", &S::radius, "m"});
  f(StoreArray<S, std::vector<std::uint8_t>>{"phase", &S::phase, nullptr});
}

// An array of a store to n entries of its empty value (zeros; identity for orientations).
inline void resize_array(Vec3Array& a, std::size_t n) { a.resize(n); }
inline void resize_array(QuatArray& a, std::size_t n) { a.resize_identity(n); }
template <class T>
void resize_array(std::vector<T>& a, std::size_t n) {
  a.assign(n, T{});
}

inline void ElementStore::resize(std::size_t n) {
  static_assert(kFreeDofs == 0, "resize_array fills `fixed` with zeros");
  for_each_element_array([&](const auto& a) { resize_array(this->*a.member, n); });
}

}  // namespace dem
