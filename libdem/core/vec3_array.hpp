// Three parallel arrays (x, y, z) of one vector quantity: the structure-of-arrays building block.
#pragma once

#include "thermodem/core/types.hpp"

#include <vector>

namespace dem {

struct Vec3Array {
  std::vector<double> x, y, z;

  void resize(std::size_t n, double value = 0.0) {
    x.assign(n, value);
    y.assign(n, value);
    z.assign(n, value);
  }
  std::size_t size() const { return x.size(); }
  Vec3 get(std::size_t i) const { return {x[i], y[i], z[i]}; }
  void set(std::size_t i, const Vec3& v) {
    x[i] = v.x();
    y[i] = v.y();
    z[i] = v.z();
  }
  double* component(int axis) { return axis == 0 ? x.data() : axis == 1 ? y.data() : z.data(); }
  const double* component(int axis) const {
    return axis == 0 ? x.data() : axis == 1 ? y.data() : z.data();
  }
};

// Four parallel arrays of a unit quaternion (w, x, y, z).
struct QuatArray {
  std::vector<double> w, x, y, z;

  void resize_identity(std::size_t n) {
    w.assign(n, 1.0);
    x.assign(n, 0.0);
    y.assign(n, 0.0);
    z.assign(n, 0.0);
  }
  std::size_t size() const { return w.size(); }
  Quat get(std::size_t i) const { return Quat(w[i], x[i], y[i], z[i]); }
  void set(std::size_t i, const Quat& q) {
    w[i] = q.w();
    x[i] = q.x();
    y[i] = q.y();
    z[i] = q.z();
  }
};

}  // namespace dem
