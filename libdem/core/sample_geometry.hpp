// The geometric description of a bonded sample, as the builder produces it and a sample
// file stores it: element centres and radii, phases, bonded pairs and face sets.
// Everything the engine needs to start (masses, stiffnesses, reference frames) is derived
// from this plus the materials, so a sample file holds nothing else.
#pragma once

#include "thermodem/core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace dem {

struct BondPair {
  Index i = 0;  // always i < j
  Index j = 0;
};

struct SampleGeometry {
  std::vector<Vec3> position;      // element centres [m]
  std::vector<double> radius;      // element radii [m]
  std::vector<Phase> phase;        // per element
  std::vector<BondPair> bonds;     // sorted by (i, j), i < j
  std::array<std::vector<Index>, kFaceCount> faces;  // element ids of S_x-, S_x+, ... sorted
  Vec3 box_min = Vec3::Zero();     // packing box [m]
  Vec3 box_max = Vec3::Zero();
  std::uint64_t seed = 0;          // seed the sample was built with
  std::string provenance;          // free text: how it was built (builder settings)

  std::size_t size() const { return position.size(); }
};

}  // namespace dem
