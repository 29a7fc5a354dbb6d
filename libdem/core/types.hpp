// Basic vector and index types shared by the engine. SI units throughout (m, s, kg, K, Pa).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace dem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using Index = std::uint32_t;

// π, defined once (M_PI is POSIX, not C++), and the volume of a sphere of radius r.
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// Phase of an element, set from its centre (matrix unless it lies in an inclusion).
enum class Phase : std::uint8_t { matrix = 0, inclusion = 1 };

// The six face sets of a cubic sample, in the order of the paper (S_x-, S_x+, S_y-, ...).
enum class Face : int { x_minus = 0, x_plus = 1, y_minus = 2, y_plus = 3, z_minus = 4, z_plus = 5 };
inline constexpr int kFaceCount = 6;
inline constexpr const char* kFaceNames[kFaceCount] = {"x_minus", "x_plus", "y_minus",
                                                       "y_plus",  "z_minus", "z_plus"};

}  // namespace dem

namespace dem {
// Loops shorter than this run on one thread: below it, OpenMP's fork and barrier cost more
// than the work (1024: the 2,000-element sample on two threads gains 25-33 % over 4096).
// Results are the same either way (every item is computed independently).
inline constexpr std::ptrdiff_t kParallelMinimum = 1024;
}  // namespace dem
