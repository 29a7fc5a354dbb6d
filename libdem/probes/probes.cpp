#include "thermodem/probes/probes.hpp"

#include "thermodem/bonds/bond_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dem {
namespace {

// Mean of component `axis` of the position over one face set, in face order.
double face_mean(const ElementStore& el, const std::vector<Index>& face, int axis) {
  const double* p = el.position.component(axis);
  double s = 0;
  for (Index e : face) s += p[e];
  return face.empty() ? 0.0 : s / static_cast<double>(face.size());
}

// Sum of component `axis` of the bond force over one face set.
double face_force(const ElementStore& el, const std::vector<Index>& face, int axis) {
  const double* f = el.force.component(axis);
  double s = 0;
  for (Index e : face) s += f[e];
  return s;
}

}  // namespace

BoxProbe probe_box(const Engine& engine) {
  const ElementStore& el = engine.elements();
  const auto& faces = engine.faces();
  BoxProbe p;
  for (int a = 0; a < 3; ++a) {
    const auto& minus = faces[2 * a];
    const auto& plus = faces[2 * a + 1];
    p.length[a] = face_mean(el, plus, a) - face_mean(el, minus, a);
    p.force_minus[a] = face_force(el, minus, a);
    p.force_plus[a] = face_force(el, plus, a);
  }
  for (int a = 0; a < 3; ++a) {
    const double area = p.length[(a + 1) % 3] * p.length[(a + 2) % 3];
    p.stress[a] = 0.5 * (p.force_minus[a] - p.force_plus[a]) / area;
  }
  return p;
}

double max_element_force(const Engine& engine) {
  const ElementStore& el = engine.elements();
  double m = 0;
  for (std::size_t e = 0; e < el.size(); ++e) m = std::max(m, el.force.get(e).norm());
  return m;
}

double residual_force_ratio(const Engine& engine) {
  const double dT = engine.temperature() - engine.reference_temperature();
  const BondStore& b = engine.bonds();
  double s = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondConstants c = bond_constants(engine.elements(), b, k);
    s += c.k_axial * c.l0 * std::fabs(c.alpha * bond_offset(b, k, dT));
  }
  const double scale = b.size() ? s / static_cast<double>(b.size()) : 0.0;
  return scale > 0 ? max_element_force(engine) / scale : 0.0;
}

double mean_hydrostatic_stress(const Engine& engine, Phase phase) {
  const ElementStore& el = engine.elements();
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t e = 0; e < el.size(); ++e)
    if (el.phase[e] == static_cast<std::uint8_t>(phase)) {
      sum += engine.element_stress(static_cast<Index>(e)).trace() / 3.0;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double mean_core_hydrostatic_stress(const Engine& engine, Phase phase) {
  const ElementStore& el = engine.elements();
  const BondStore& b = engine.bonds();
  const auto p = static_cast<std::uint8_t>(phase);
  std::vector<std::uint8_t> rim(el.size(), 0);  // touches a bond leaving the phase
  for (std::size_t k = 0; k < b.size(); ++k)
    if (el.phase[b.i[k]] != el.phase[b.j[k]]) rim[b.i[k]] = rim[b.j[k]] = 1;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t e = 0; e < el.size(); ++e)
    if (el.phase[e] == p && !rim[e]) {
      sum += engine.element_stress(static_cast<Index>(e)).trace() / 3.0;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double max_bond_force(const Engine& engine) {
  BondResults r;
  evaluate_bonds(engine.elements(), engine.bonds(), r, engine.evaluated_temperature_offset(), engine.threads());
  double m = 0;
  for (std::size_t k = 0; k < r.size(); ++k) m = std::max(m, r.force_j.get(k).norm());
  return m;
}

}  // namespace dem
