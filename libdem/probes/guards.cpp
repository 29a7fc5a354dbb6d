#include "thermodem/probes/guards.hpp"

#include "thermodem/bonds/bond_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dem {
namespace {

const char* const kAxis[3] = {"x", "y", "z"};

std::string number(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

std::string where(const Engine& engine) { return "iteration " + std::to_string(engine.iteration()) + ": "; }

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// The first non-finite component of v, as "x = nan".
std::string bad_component(const Vec3& v) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(v[a])) return std::string(kAxis[a]) + " = " + number(v[a]);
  return "";
}

// The bond of element e whose force or torque is not finite, if any: the source of a non-finite
// force sum (a bond with finite ends gives a finite force; this names where it came in).
std::string bad_bond_of(const Engine& engine, Index e) {
  const BondStore& b = engine.bonds();
  const double dT = engine.evaluated_temperature_offset();
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.i[k] != e && b.j[k] != e) continue;
    if (b.broken[k]) continue;
    const BeamResult r = bond_result(engine.elements(), b, k, dT);
    if (!finite(r.force_j) || !finite(r.torque_i) || !finite(r.torque_j))
      return "; from bond " + std::to_string(k) + " (elements " + std::to_string(b.i[k]) + "-" +
             std::to_string(b.j[k]) + "): its " +
             (finite(r.force_j) ? std::string("torque is not finite") : "force " + bad_component(r.force_j) + " N");
  }
  return "";
}

Vec3 face_lengths(const Vec3Array& p, const std::array<std::vector<Index>, kFaceCount>& faces) {
  Vec3 L;
  for (int a = 0; a < 3; ++a) {
    double s[2] = {0, 0};
    for (int side = 0; side < 2; ++side) {
      const auto& face = faces[2 * a + side];
      const double* c = p.component(a);
      for (Index e : face) s[side] += c[e];
      if (!face.empty()) s[side] /= static_cast<double>(face.size());
    }
    L[a] = s[1] - s[0];
  }
  return L;
}

}  // namespace

void check_state(const Engine& engine, double escape_fraction) {
  const double T = engine.temperature();
  if (!std::isfinite(T)) throw PhysicsFault(where(engine) + "the temperature is " + number(T) + " K");
  const ElementStore& el = engine.elements();
  const Vec3 lo = engine.box_min(), hi = engine.box_max();
  const Vec3 margin = (hi - lo) * escape_fraction;  // inf: no escape test
  for (std::size_t i = 0; i < el.size(); ++i) {
    const Index e = static_cast<Index>(i);
    const std::string elem = "element " + std::to_string(i);
    const Vec3 x = el.position.get(i);
    if (!finite(x)) throw PhysicsFault(where(engine) + elem + ": position " + bad_component(x) + " m");
    const Vec3 v = el.velocity.get(i);
    if (!finite(v)) throw PhysicsFault(where(engine) + elem + ": velocity " + bad_component(v) + " m/s");
    const Vec3 w = el.angular_velocity.get(i);
    if (!finite(w)) throw PhysicsFault(where(engine) + elem + ": angular velocity " + bad_component(w) + " rad/s");
    const Quat q = el.orientation.get(i);
    if (!std::isfinite(q.w()) || !finite(q.vec()))
      throw PhysicsFault(where(engine) + elem + ": orientation quaternion not finite");
    const Vec3 f = el.force.get(i);
    if (!finite(f))
      throw PhysicsFault(where(engine) + elem + ": force " + bad_component(f) + " N" + bad_bond_of(engine, e));
    const Vec3 t = el.torque.get(i);
    if (!finite(t))
      throw PhysicsFault(where(engine) + elem + ": torque " + bad_component(t) + " N m" + bad_bond_of(engine, e));
    for (int a = 0; a < 3; ++a) {
      const double out = std::max(lo[a] - x[a], x[a] - hi[a]);
      if (out > margin[a])
        throw PhysicsFault(where(engine) + elem + " left the sample: position " + kAxis[a] + " = " + number(x[a]) +
                           " m is " + number(out) + " m outside the box [" + number(lo[a]) + ", " + number(hi[a]) +
                           "] m, more than guards.escape_fraction " + number(escape_fraction) + " of its side (" +
                           number(margin[a]) + " m)");
    }
  }
}

EnergyGuard::EnergyGuard(const Engine& engine, double max_temperature_offset_K, double max_strain)
    : dT_max_(std::fabs(max_temperature_offset_K)), strain_max_(std::fabs(max_strain)) {
  const BondStore& b = engine.bonds();
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondConstants c = bond_constants(engine.elements(), b, k);
    stiffness_sum_ += 0.5 * c.k_axial * c.l0 * c.l0;
    alpha_max_ = std::max(alpha_max_, std::fabs(c.alpha));
  }
  length_at_bonding_ = face_lengths(engine.elements().reference_position, engine.faces());
}

double EnergyGuard::box_strain(const Engine& engine) const {
  const Vec3 L = face_lengths(engine.elements().position, engine.faces());
  double eps = 0;
  for (int a = 0; a < 3; ++a)
    if (length_at_bonding_[a] > 0) eps = std::max(eps, std::fabs(L[a] / length_at_bonding_[a] - 1.0));
  return eps;
}

void EnergyGuard::reach(const Engine& engine) {
  dT_max_ = std::max(dT_max_, std::fabs(engine.temperature() - engine.reference_temperature()));
  strain_max_ = std::max(strain_max_, box_strain(engine));
}

std::optional<EnergyGuard::Excess> EnergyGuard::excess(const Engine& engine, double factor) const {
  if (!std::isfinite(factor)) return std::nullopt;
  const double ke = engine.kinetic_energy(), b = bound(engine), limit = factor * b;
  if (!(ke > limit)) return std::nullopt;
  return Excess{ke, limit,
                "kinetic energy " + number(ke) + " J exceeds guards.kinetic_energy_factor " + number(factor) +
                    " times the most elastic energy the loads can store (" + number(b) + " J at T = " +
                    number(engine.temperature()) + " K, box strain " + number(box_strain(engine)) +
                    "): energy is being created (a time step or a load too large?)"};
}

double EnergyGuard::bound(const Engine& engine) const {
  const double dT = std::max(dT_max_, std::fabs(engine.temperature() - engine.reference_temperature()));
  const double strain = alpha_max_ * dT + std::max(strain_max_, box_strain(engine)) + 1e-12;
  return stiffness_sum_ * strain * strain;
}

}  // namespace dem
