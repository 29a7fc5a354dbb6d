#include "thermodem/integrator/critical_time_step.hpp"

#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/types.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

CriticalTimeStep critical_time_step(const ElementStore& el, const BondStore& bonds, double k) {
  if (!(k >= 2.0 * kPi))
    throw std::invalid_argument("time-step safety factor k must be >= 2 pi (eq. 10), got " +
                                std::to_string(k));
  const double inf = std::numeric_limits<double>::infinity();
  double axial = inf, bend = inf, twist = inf;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const Index i = bonds.i[b], j = bonds.j[b];
    const double m_red = el.mass[i] * el.mass[j] / (el.mass[i] + el.mass[j]);
    const double I_red = el.inertia[i] * el.inertia[j] / (el.inertia[i] + el.inertia[j]);
    const double I_min = std::min(el.inertia[i], el.inertia[j]);
    const BondConstants k = bond_constants(el, bonds, b);
    axial = std::min(axial, std::sqrt(m_red / k.k_axial));
    bend = std::min(bend, std::sqrt(I_min / (6.0 * k.k_bend)));
    twist = std::min(twist, std::sqrt(I_red / k.k_twist));
  }
  CriticalTimeStep c;
  c.axial_s = axial;
  c.rotational_s = std::min(bend, twist);
  c.t_os_min_s = std::min(axial, c.rotational_s);
  c.governing = c.t_os_min_s == axial ? "axial" : (bend <= twist ? "bending" : "twist");
  c.dt_s = c.t_os_min_s / k;
  return c;
}

}  // namespace dem
