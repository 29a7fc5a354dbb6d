#include "thermodem/failure/softening.hpp"

#include "thermodem/bonds/bond_loop.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace dem {

double softening_keep(double peak_opening, double final_opening, double max_opening) {
  if (final_opening <= peak_opening || max_opening >= final_opening) return 0.0;  // no softening branch, or past it
  if (max_opening <= peak_opening) return 1.0;
  return peak_opening * (final_opening - max_opening) / (max_opening * (final_opening - peak_opening));
}

double softening_dissipated_share(double peak_opening, double final_opening, double max_opening) {
  if (final_opening <= peak_opening) return 1.0;
  return std::clamp((max_opening - peak_opening) / (final_opening - peak_opening), 0.0, 1.0);
}

double equivalent_opening(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                          double dT) {
  const double u = reference_result(el, bonds, b, k, dT).energy;
  return std::sqrt(2.0 * std::max(u, 0.0) / k.k_axial);
}

double equivalent_opening(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  return equivalent_opening(el, bonds, b, kept_bond_constants(el, bonds, b), dT);
}

namespace {

// Bond b entering the law through element e's criterion, at its current opening.
SofteningBond entering(const ElementStore& el, const BondStore& bonds, std::size_t b, Index e,
                       const Material& m, double dT) {
  const BondConstants c = kept_bond_constants(el, bonds, b);
  const double k = c.k_axial;
  const double area = bonds.facet_area[b];
  const double w = equivalent_opening(el, bonds, b, c, dT);
  SofteningBond s;
  s.bond = static_cast<Index>(b);
  s.element = e;
  s.peak_opening_m = std::max(w, m.sigma_f_mu_Pa * area / k);
  s.final_opening_m = 2.0 * m.fracture_energy_J_per_m2 * area / (k * s.peak_opening_m);
  s.max_opening_m = w;
  s.keep = softening_keep(s.peak_opening_m, s.final_opening_m, s.max_opening_m);
  return s;
}

bool by_bond(const SofteningBond& a, const SofteningBond& b) { return a.bond < b.bond; }

// The triggered elements' tensile bonds not yet in the law, into bonds.softening (sorted; a bond
// two elements select at once enters through the first of them in `triggered`).
void enter(const ElementStore& el, BondStore& bonds, const Adjacency& adj, const SofteningStep& step) {
  std::vector<SofteningBond> fresh;
  for (std::size_t k = 0; k < step.triggered.size(); ++k) {
    const Index e = step.triggered[k];
    const Material& m = step.materials[el.phase[e]];
    for_each_tensile_bond(el, bonds, adj, e, step.directions[k], [&](std::uint32_t b) {
      if (std::binary_search(bonds.softening.begin(), bonds.softening.end(), SofteningBond{b}, by_bond))
        return;  // already in the law
      fresh.push_back(entering(el, bonds, b, e, m, step.dT));
    });
  }
  if (fresh.empty()) return;
  std::stable_sort(fresh.begin(), fresh.end(), by_bond);
  fresh.erase(std::unique(fresh.begin(), fresh.end(), [](const auto& a, const auto& b) { return a.bond == b.bond; }),
              fresh.end());
  std::vector<SofteningBond> merged;
  merged.reserve(bonds.softening.size() + fresh.size());
  std::merge(bonds.softening.begin(), bonds.softening.end(), fresh.begin(), fresh.end(), std::back_inserter(merged),
             by_bond);
  bonds.softening.swap(merged);
}

}  // namespace

std::size_t soften(const ElementStore& el, BondStore& bonds, const Adjacency& adj, const SofteningStep& step,
                   std::vector<BreakEvent>& log) {
  enter(el, bonds, adj, step);
  softening_openings(el, bonds, step.dT, step.scratch);
  std::size_t broken = 0;
  for (std::size_t k = 0; k < bonds.softening.size(); ++k) {
    SofteningBond& s = bonds.softening[k];
    s.max_opening_m = std::max(s.max_opening_m, step.scratch.opening[k]);
    s.keep = softening_keep(s.peak_opening_m, s.final_opening_m, s.max_opening_m);
    if (s.keep > 0) continue;
    bonds.broken[s.bond] = 1;
    BreakEvent ev;
    ev.iteration = step.iteration;
    ev.temperature_K = step.temperature_K;
    ev.element = s.element;
    ev.bond = s.bond;
    ev.position = el.position.get(s.element);
    ev.hydrostatic_Pa = step.virial_sum[s.element] / (6.0 * step.volume[s.element]);
    log.push_back(ev);
    ++broken;
  }
  if (broken > 0)
    bonds.softening.erase(std::remove_if(bonds.softening.begin(), bonds.softening.end(),
                                         [&](const SofteningBond& s) { return bonds.broken[s.bond] != 0; }),
                          bonds.softening.end());
  return broken;
}

void derive_softening_keep(BondState& bonds) {
  for (SofteningBond& s : bonds.softening) s.keep = softening_keep(s.peak_opening_m, s.final_opening_m, s.max_opening_m);
}

}  // namespace dem
