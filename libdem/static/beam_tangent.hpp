// The tangent stiffness of one cohesive beam (bonds/cohesive_beam.hpp) at its bonded
// configuration: the law linearised about identity orientations and the initial chord, where
// it is the Euler-Bernoulli beam with torsion (a series interface beam is the same with its
// series stiffnesses: bond_constants() gives them).
#pragma once

#include "thermodem/bonds/bond_loop.hpp"

#include <Eigen/Core>

namespace dem {

// Degrees of freedom (u_i, theta_i, u_j, theta_j): translations [m] and rotation vectors [rad].
using Mat12 = Eigen::Matrix<double, 12, 12>;

// In the bond's frame (x along the chord), a beam of length L with the law's coefficients
// k_axial = E S / L, k_bend = E I / L, k_twist = G J / L: the generalised forces the beam puts
// on its ends are -K d for end displacements d.
Mat12 beam_tangent_local(double L, double k_axial, double k_bend, double k_twist);

// The same in the lab frame: T K T^T, T = diag(R, R, R, R), R the rotation of the triad at
// bonding (c.frame0), at the initial length c.l0.
Mat12 beam_tangent(const BondConstants& c);

}  // namespace dem
