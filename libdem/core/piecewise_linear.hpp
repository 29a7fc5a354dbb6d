#pragma once
// A function of time given by points strictly increasing in t: linear between neighbouring
// points, held at the first value before them and at the last after them.
#include <functional>
#include <vector>

namespace dem {

// `time` and `value` read a point's t [s] and value: member pointers or callables.
template <class Point, class Time, class Value>
double piecewise_linear(const std::vector<Point>& points, double t, Time time, Value value) {
  if (t <= std::invoke(time, points.front())) return std::invoke(value, points.front());
  for (std::size_t k = 1; k < points.size(); ++k)
    if (t <= std::invoke(time, points[k])) {
      const double ta = std::invoke(time, points[k - 1]), tb = std::invoke(time, points[k]);
      const double va = std::invoke(value, points[k - 1]), vb = std::invoke(value, points[k]);
      return va + (vb - va) * ((t - ta) / (tb - ta));
    }
  return std::invoke(value, points.back());
}

}  // namespace dem
