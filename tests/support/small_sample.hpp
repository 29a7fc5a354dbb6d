// The small built sample the unit tests share: 1,500 elements in a 1 mm cube, the periodic
// packing cut along the faces (the default), seed 11; built once per test process.
#pragma once

#include "thermodem/builder/sample_builder.hpp"

namespace dem::testing {

inline const SampleGeometry& small_packed_sample() {
  static const SampleGeometry s = [] {
    PackingSpec spec;
    spec.elements = 1500;
    spec.box_side_m = 1.0e-3;
    spec.solid_fraction = 0.58;
    spec.seed = 11;
    return build_sample(spec);
  }();
  return s;
}

}  // namespace dem::testing
