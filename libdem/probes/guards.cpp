#include "thermodem/probes/guards.hpp"

#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/probes/vibration.hpp"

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
  dT_max_ = std::max(dT_max_, engine.max_temperature_offset());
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
  const double dT = std::max(dT_max_, engine.max_temperature_offset());
  const double strain = alpha_max_ * dT + std::max(strain_max_, box_strain(engine)) + 1e-12;
  return stiffness_sum_ * strain * strain;
}

namespace {

// What to change for a stage that is not quasi-static: the damping while it is below the
// bundled scenarios' (a scenario written from the key table alone had 0), then the rate.
std::string remedy(const Engine& engine, const StageEnd& st) {
  constexpr double kBundled = 0.3;
  const double lambda = engine.local_damping();
  if (lambda < kBundled)
    return "raise integrator.local_damping (" + number(lambda) + " here; the bundled scenarios use 0.3)" +
           (st.fix.empty() ? "" : ", or " + st.fix);
  return st.fix.empty() ? "raise integrator.local_damping (" + number(lambda) + " here)" : st.fix;
}

// The energy a temperature offset dT would store with every bond's free-length change blocked,
// a strain of 1e-12 added as in EnergyGuard (a sample at rest at T0 stores round-off):
// sum_b k_axial l0^2 (|alpha dT| + 1e-12)^2 / 2 [J].
double blocked_thermal_energy(const Engine& engine, double dT) {
  const BondStore& b = engine.bonds();
  double s = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondConstants c = bond_constants(engine.elements(), b, k);
    const double strain = std::fabs(c.alpha * dT) + 1e-12;
    s += 0.5 * c.k_axial * c.l0 * c.l0 * strain * strain;
  }
  return s;
}

// The kinetic energy of the motion other than a homogeneous one [J]: the elements' kinetic
// energy less that of the velocity field u + diag(edot) (x - c) fitted by mass-weighted least
// squares (c the centre of mass; per axis, the mean velocity and the strain rate are orthogonal
// regressors). What remains is vibration: a ramp expands a free sample at the strain rate
// alpha dT/dt, a tensile test stretches it, and neither motion is a departure from
// quasi-static loading. The fit is a projection, so the result lies in [0, kinetic_energy()].
double vibration_energy(const Engine& engine) {
  const ElementStore& el = engine.elements();
  double M = 0;
  Vec3 c = Vec3::Zero(), p = Vec3::Zero();
  for (std::size_t e = 0; e < el.size(); ++e) {
    M += el.mass[e];
    c += el.mass[e] * el.position.get(e);
    p += el.mass[e] * el.velocity.get(e);
  }
  if (!(M > 0)) return 0.0;
  c /= M;
  Vec3 sxx = Vec3::Zero(), sxv = Vec3::Zero();
  for (std::size_t e = 0; e < el.size(); ++e) {
    const Vec3 d = el.position.get(e) - c;
    sxx += el.mass[e] * d.cwiseProduct(d);
    sxv += el.mass[e] * d.cwiseProduct(el.velocity.get(e));
  }
  double fitted = 0.5 * p.squaredNorm() / M;
  for (int a = 0; a < 3; ++a)
    if (sxx[a] > 0) fitted += 0.5 * sxv[a] * sxv[a] / sxx[a];
  return std::max(0.0, engine.kinetic_energy() - fitted);
}

}  // namespace

Vibration vibration(const Engine& engine, double load_offset_K) {
  // Against the elastic energy, or a hundredth of the blocked thermal energy when the sample
  // stores less: a single phase expands freely, a sample at rest at T0 stores nothing, and
  // their elastic energy is round-off (a damped 300-element single phase ends a ramp with
  // vibration 1.7e-4 of the blocked energy).
  Vibration v;
  v.kinetic_J = vibration_energy(engine);
  v.elastic_J = engine.elastic_energy();
  const double dT = std::max(engine.max_temperature_offset(), std::fabs(load_offset_K));
  v.reference_J = std::max(v.elastic_J, 1e-2 * blocked_thermal_energy(engine, dT));
  v.ratio = v.reference_J > 0 ? v.kinetic_J / v.reference_J : 0.0;
  return v;
}

namespace {

void tensile_warnings(std::vector<GuardWarning>& out, const GuardSettings& g, const StageEnd& st,
                      const std::string& fix) {
  const StageEnd::Tensile& t = *st.tensile;
  if (t.E_fit_Pa != 0) {
    const double off = std::fabs(t.E_secant_Pa / t.E_fit_Pa - 1.0);
    if (off > g.modulus_fit_mismatch)
      out.push_back({"E_M_fit_mismatch", off, g.modulus_fit_mismatch,
                     st.path + ": E_M " + number(t.E_secant_Pa) + " Pa (secant) is " + number(100 * off) +
                         " % off its fit " + number(t.E_fit_Pa) + " Pa, more than guards.modulus_fit_mismatch " +
                         number(g.modulus_fit_mismatch) + ": sigma_xx did not follow eps_xx quasi-statically; " + fix});
  }
  for (const auto& [axis, nu] : {std::pair<const char*, double>{"y", t.nu_y}, {"z", t.nu_z}}) {
    const std::string q = std::string("nu_M_") + axis;
    if (!(nu > -1.0 && nu < 0.5)) {
      out.push_back({q, nu, nu < 0.5 ? -1.0 : 0.5,
                     st.path + ": " + q + " = " + number(nu) + " lies outside (-1, 0.5), where an isotropic solid's "
                         "Poisson ratio lies: the lateral faces were still moving; " + fix});
      continue;
    }
    if (!st.calibrated_nu) continue;
    const auto [lo, hi] = *st.calibrated_nu;
    const double off = std::max(lo - nu, nu - hi);
    if (off > g.nu_calibration_offset)
      out.push_back({q, nu, g.nu_calibration_offset,
                     st.path + ": " + q + " = " + number(nu) + " is " + number(off) + " from the phases' calibrated nu_M (" +
                         (lo == hi ? number(lo) : "[" + number(lo) + ", " + number(hi) + "]") +
                         "), more than guards.nu_calibration_offset " + number(g.nu_calibration_offset) + "; " + fix});
  }
}

}  // namespace

std::optional<GuardWarning> cracking_warning(const GuardSettings& g, const StageEnd& st, double mean) {
  if (!std::isfinite(g.cracking_kinetic_ratio) || !(mean > g.cracking_kinetic_ratio)) return std::nullopt;
  return GuardWarning{"cracking_kinetic_ratio", mean, g.cracking_kinetic_ratio,
                      st.path + " cracked the sample with kinetic energy " + number(mean) +
                          " of the bonds' elastic energy after its first break, above guards.cracking_kinetic_ratio " +
                          number(g.cracking_kinetic_ratio) + ": the breaks' stress waves break more bonds, the damaged "
                          "state is not quasi-static and depends on the loading rate (docs/paper-reproduction.md); " +
                          (st.fix.empty() ? "lower the loading rate" : st.fix) +
                          (st.rate_control.empty() ? "" : ", or set " + st.rate_control)};
}

std::vector<GuardWarning> stage_end_warnings(const Engine& engine, const GuardSettings& g, const StageEnd& st) {
  return stage_end_warnings(engine, g, st, vibration(engine));
}

std::vector<GuardWarning> stage_end_warnings(const Engine& engine, const GuardSettings& g, const StageEnd& st,
                                             const Vibration& v) {
  std::vector<GuardWarning> out;
  const std::string fix = remedy(engine, st);
  if (std::isfinite(g.kinetic_strain_ratio) && v.ratio > g.kinetic_strain_ratio)
    out.push_back({"kinetic_strain_ratio", v.ratio, g.kinetic_strain_ratio,
                   st.path + " ended with vibration kinetic energy " + number(v.kinetic_J) + " J (beyond the "
                       "homogeneous expansion and stretch), " + number(v.ratio) + " of the bonds' elastic energy " +
                       number(v.elastic_J) + " J (guards.kinetic_strain_ratio " + number(g.kinetic_strain_ratio) +
                       "): the sample is not at rest, its results are read off a vibrating state; " + fix});
  if (st.relaxed) {
    const double r = residual_force_ratio(engine);
    if (r > g.residual_force_ratio)
      out.push_back({"residual_force_ratio", r, g.residual_force_ratio,
                     st.path + " ended with residual force ratio " + number(r) + " above guards.residual_force_ratio " +
                         number(g.residual_force_ratio) + ": the sample is not at rest; " + fix});
  }
  if (st.cracking_kinetic_ratio)
    if (auto w = cracking_warning(g, st, *st.cracking_kinetic_ratio)) out.push_back(std::move(*w));
  if (st.tensile) tensile_warnings(out, g, st, fix);
  return out;
}

}  // namespace dem
