// Isotropy of a bond network: the second-order fabric tensor F = (1/Nb) sum over bonds of
// n (x) n, n the unit chord x_j - x_i of a bond (Oda's fabric tensor; trace 1). An isotropic
// network has F = I/3, so three eigenvalues 1/3; bonds all along one axis give (0, 0, 1).
// Pure functions, no I/O; one fixed summation order (bond order), so results are bit-reproducible.
//
// The faces of a cubic sample remove the bonds that would cross them, but the six faces do
// so symmetrically: a second-order tensor with the cube's symmetry is a multiple of I, so the
// faces do not bias F of a cube in expectation (they do bias the fourth-order fabric). The
// interior fabric (bonds whose both ends are away from every face) is reported beside the
// whole sample's to show that, and to catch a packing that layers along its walls.
#pragma once

#include "thermodem/core/sample_geometry.hpp"
#include "thermodem/core/types.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace dem {

struct Fabric {
  std::size_t bonds = 0;                // bonds counted
  Mat3 tensor = Mat3::Zero();           // F = (1/Nb) sum n (x) n, trace 1 (zero when bonds == 0)
  std::array<double, 3> eigenvalues{};  // of F, ascending (zero when bonds == 0)
  double eigenvalue_spread = 0;         // lambda_max - lambda_min: 0 isotropic, 1 all along one axis
  double deviatoric_norm = 0;           // |F - I/3| (Frobenius): 0 isotropic, sqrt(2/3) = 0.8165 all
                                        // along one axis (0 when bonds == 0)
};

// Fabric of the bonds (i, j) between `position`s; `keep` (may be empty: all bonds) selects
// the bonds counted. Throws std::invalid_argument on an end out of range or a zero-length chord.
Fabric bond_fabric(const std::vector<Vec3>& position, const std::vector<BondPair>& bonds,
                   const std::function<bool(const BondPair&)>& keep = {});

// The whole sample's fabric and the interior one.
struct SampleFabric {
  Fabric all;                    // every bond
  Fabric interior;               // bonds whose both centres lie farther than margin_m from every box face
  double margin_m = 0;           // margin_radii x the sample's mean radius
  std::size_t interior_elements = 0;  // elements farther than margin_m from every face
  double interior_coordination = 0;   // mean bond count of those elements (bonds to any element):
                                      // the bulk coordination, without the faces' missing bonds
  double interior_solid_fraction = 0; // sphere volume of those elements over the volume their
                                      // centres fill, (side - 2 margin)^3: the bulk packing density
};

// Fabric of a sample's bonds, all and interior ones (margin in mean radii; default 2).
SampleFabric sample_fabric(const SampleGeometry& sample, double margin_radii = 2.0);

}  // namespace dem
