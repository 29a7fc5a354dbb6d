// Bit-for-bit comparison of two engines' states, for the determinism tests (thread counts,
// resizes, failure rules).
#pragma once

#include "thermodem/engine/engine.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

namespace dem::testing {

template <class T>
bool same_array(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
inline bool same_array(const Vec3Array& a, const Vec3Array& b) {
  return same_array(a.x, b.x) && same_array(a.y, b.y) && same_array(a.z, b.z);
}
inline bool same_array(const QuatArray& a, const QuatArray& b) {
  return same_array(a.w, b.w) && same_array(a.x, b.x) && same_array(a.y, b.y) && same_array(a.z, b.z);
}

// Every element and bond array, the break log and the iteration, bit for bit.
inline void check_same_state(const Engine& a, const Engine& b) {
  CHECK(a.iteration() == b.iteration());
  for_each_element_array([&](const auto& arr) {
    INFO("elements." << arr.name);
    CHECK(same_array(a.elements().*arr.member, b.elements().*arr.member));
  });
  for_each_bond_state_array([&](const auto& arr) {
    INFO("bonds." << arr.name);
    CHECK(same_array(a.bonds().*arr.member, b.bonds().*arr.member));
  });
  REQUIRE(a.break_log().size() == b.break_log().size());
  for (std::size_t k = 0; k < a.break_log().size(); ++k) {
    CHECK(a.break_log()[k].bond == b.break_log()[k].bond);
    CHECK(a.break_log()[k].iteration == b.break_log()[k].iteration);
  }
}

}  // namespace dem::testing
