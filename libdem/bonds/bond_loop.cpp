// The bond loop's per-bond pieces (bonds/bond_loop.hpp): the class table, a bond's constants
// and its geometry at bonding, the scalar reference every vector lane matches, and the energy.
// The loop itself: bond_pass.cpp over bonds/bond_evaluation.hpp and beam_evaluator.hpp.
#include "thermodem/bonds/bond_loop.hpp"

#include "thermodem/bonds/beam_evaluator.hpp"
#include "thermodem/bonds/cohesive_beam.hpp"

#include <stdexcept>

namespace dem {
namespace {

// The scalar reference for one bond: its constants k (bond_constants(), the triad by Eigen's
// FromTwoVectors) as cohesive_beam()'s arguments, and cohesive_beam()'s result (exact twist).
struct ReferenceBeam {
  BeamKinematics kinematics;
  BeamStiffness stiffness;
};
ReferenceBeam reference_beam(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                             double dT) {
  const Index i = bonds.i[b], j = bonds.j[b];
  return {{el.position.get(i), el.position.get(j), el.orientation.get(i), el.orientation.get(j), k.frame0},
          {k.l0 * (1.0 + k.alpha * bond_offset(bonds, b, dT)), k.k_axial, k.k_bend, k.k_twist}};
}

}  // namespace

BondClasses bond_classes(const std::vector<Material>& materials, bool series_interfaces) {
  if (materials.empty()) throw std::invalid_argument("bond classes: no material given");
  const Material& m = materials[0];
  const Material& p = materials.size() > 1 ? materials[1] : materials[0];
  BondClasses c;
  auto set = [&c](int cls, const Material& a, const Material& b, double alpha, bool series) {
    c.E_a[cls] = a.E_mu_Pa;
    c.G_a[cls] = a.shear_modulus();
    c.half_R_a[cls] = a.R_mu * 0.5;
    c.E_b[cls] = b.E_mu_Pa;
    c.G_b[cls] = b.shear_modulus();
    c.half_R_b[cls] = b.R_mu * 0.5;
    c.alpha[cls] = alpha;
    c.series[cls] = series ? ~std::uint64_t{0} : 0;
  };
  set(0, m, m, m.alpha_mu_per_K, false);
  set(1, p, p, p.alpha_mu_per_K, false);
  set(2, m, p, 0.5 * (m.alpha_mu_per_K + p.alpha_mu_per_K), true);
  c.interface_offset = series_interfaces ? 2 : 0;
  return c;
}

namespace {

// Bond b's constants for its length and triad at bonding l0 and frame0: the stiffness from its
// class and its ends' radii.
BondConstants constants_at(const ElementStore& el, const BondStore& bonds, std::size_t b, double l0,
                           const Quat& frame0) {
  BondConstants k;
  k.l0 = l0;
  const ClassConstants c = class_constants(bonds.classes, bonds.classes.class_of(bonds.type[b], bonds.material[b]),
                                           el.radius[bonds.i[b]] + el.radius[bonds.j[b]], l0);
  k.alpha = c.alpha;
  k.k_axial = c.k.k_axial;
  k.k_bend = c.k.k_bend;
  k.k_twist = c.k.k_twist;
  k.frame0 = frame0;
  return k;
}

}  // namespace

BondConstants bond_constants(const ElementStore& el, const BondStore& bonds, std::size_t b) {
  const Vec3 xi = el.reference_position.get(bonds.i[b]), xj = el.reference_position.get(bonds.j[b]);
  const Vec3 d0 = xj - xi;
  return constants_at(el, bonds, b, beam_law::length(d0.x(), d0.y(), d0.z()), beam_frame0(xi, xj));
}

BondConstants kept_bond_constants(const ElementStore& el, const BondStore& bonds, std::size_t b) {
  if (bonds.l0.size() != bonds.size() || bonds.frame0.size() != bonds.size()) return bond_constants(el, bonds, b);
  return constants_at(el, bonds, b, bonds.l0[b], bonds.frame0.get(b));
}

void derive_bond_geometry(const ElementStore& el, BondStore& bonds) {
  bonds.frame0.resize_identity(bonds.size());
  bonds.l0.assign(bonds.size(), 0.0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const BondConstants k = bond_constants(el, bonds, b);  // the scalar reference's own, so the same bits
    bonds.frame0.set(b, k.frame0);
    bonds.l0[b] = k.l0;
  }
}

BeamResult reference_result(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                            double dT) {
  const ReferenceBeam r = reference_beam(el, bonds, b, k, dT);
  return cohesive_beam(r.kinematics, r.stiffness);
}

BeamResult reference_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  return reference_result(el, bonds, b, kept_bond_constants(el, bonds, b), dT);
}

BeamResult bond_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  if (bonds.broken[b]) return BeamResult{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
  BeamResult r = reference_result(el, bonds, b, dT);
  if (bonds.softening.empty()) return r;
  const double keep = bond_keep(bonds, b);  // the loop's scaling (bond_evaluation.hpp), component by component
  for (Vec3* v : {&r.force_j, &r.torque_i, &r.torque_j})
    for (int c = 0; c < 3; ++c) (*v)[c] *= keep;
  r.virial *= keep;
  r.energy *= keep;
  return r;
}

double bond_energy(const ElementStore& el, const BondStore& bonds, double dT) {
  double u = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (!bonds.broken[b]) u += bond_result(el, bonds, b, dT).energy;
  return u;
}

}  // namespace dem
