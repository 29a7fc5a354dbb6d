#include "thermodem/static/beam_tangent.hpp"

namespace dem {

Mat12 beam_tangent_local(double L, double k_axial, double k_bend, double k_twist) {
  // The law linearised (cohesive_beam.hpp): with a chord e = x, Du = u_j - u_i and
  // phi_k = theta_k,perp - e x Du / L, the force on j is -k_axial Du_x e + 6 k_bend / L
  // (phi_i + phi_j) x e and the moments -2 k_bend (2 phi_i + phi_j) +- k_twist (theta_j - theta_i)_x e.
  Mat12 K = Mat12::Zero();
  const double a = k_axial, s = 12.0 * k_bend / (L * L), c = 6.0 * k_bend / L, t = k_twist;
  const double b4 = 4.0 * k_bend, b2 = 2.0 * k_bend;
  // Axial: u_x at 0 and 6.
  K(0, 0) = K(6, 6) = a;
  K(0, 6) = K(6, 0) = -a;
  // Torsion: theta_x at 3 and 9.
  K(3, 3) = K(9, 9) = t;
  K(3, 9) = K(9, 3) = -t;
  // Bending in the x-y plane: (u_y, theta_z) at (1, 5) and (7, 11); in the x-z plane:
  // (u_z, theta_y) at (2, 4) and (8, 10), whose coupling has the opposite sign.
  struct Plane {
    int v_i, th_i, v_j, th_j;
    double sign;
  };
  for (const Plane p : {Plane{1, 5, 7, 11, 1.0}, Plane{2, 4, 8, 10, -1.0}}) {
    const int v[4] = {p.v_i, p.th_i, p.v_j, p.th_j};
    const double cc = p.sign * c;
    const double k[4][4] = {{s, cc, -s, cc}, {cc, b4, -cc, b2}, {-s, -cc, s, -cc}, {cc, b2, -cc, b4}};
    for (int r = 0; r < 4; ++r)
      for (int q = 0; q < 4; ++q) K(v[r], v[q]) = k[r][q];
  }
  return K;
}

Mat12 beam_tangent(const BondConstants& c) {
  const Mat12 local = beam_tangent_local(c.l0, c.k_axial, c.k_bend, c.k_twist);
  const Mat3 R = c.frame0.toRotationMatrix();
  Mat12 K;
  for (int r = 0; r < 4; ++r)  // block by block: R K_rs R^T
    for (int s = 0; s < 4; ++s) K.block<3, 3>(3 * r, 3 * s) = R * local.block<3, 3>(3 * r, 3 * s) * R.transpose();
  return K;
}

}  // namespace dem
