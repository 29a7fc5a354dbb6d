#include "thermodem/failure/nonlocal_stress.hpp"

#include "thermodem/core/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem {

NonlocalWeights nonlocal_weights(const Vec3Array& reference, const std::vector<std::uint8_t>& phase,
                                 const std::vector<double>& volume, double radius) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("nonlocal failure rule: the radius must be a finite number > 0 m, got " +
                                std::to_string(radius));
  const std::size_t n = reference.size();
  NonlocalWeights w;
  w.offset.assign(n + 1, 0);
  if (n == 0) return w;
  std::vector<Vec3> x(n);
  Vec3 lo = reference.get(0), hi = lo;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = reference.get(i);
    lo = lo.cwiseMin(x[i]);
    hi = hi.cwiseMax(x[i]);
  }
  // Cells at least the radius wide (so the 27 around an element hold its whole ball), and no
  // narrower than the span over the cube root of n (so a small radius makes about n cells, not more).
  const double span = (hi - lo).maxCoeff();
  const double cell = std::max(radius, span / std::cbrt(static_cast<double>(n)));
  builder::CellList cells;
  cells.build(builder::CellGrid::make(lo, hi, cell), x, n);
  const double l2 = radius * radius;
  std::vector<Index> near;
  std::vector<double> raw;
  for (std::size_t i = 0; i < n; ++i) {
    near.clear();
    cells.for_each_near(x[i], [&](Index j) {
      if (j != i && phase[j] == phase[i] && (x[j] - x[i]).squaredNorm() < l2) near.push_back(j);
    });
    std::sort(near.begin(), near.end());
    near.insert(near.begin(), static_cast<Index>(i));
    raw.clear();
    double total = 0;
    for (Index j : near) {
      raw.push_back(bell_weight((x[j] - x[i]).squaredNorm(), l2) * volume[j]);
      total += raw.back();
    }
    for (std::size_t k = 0; k < near.size(); ++k) {
      w.neighbour.push_back(near[k]);
      w.weight.push_back(raw[k] / total);  // alone: Omega_i / Omega_i = 1 exactly
    }
    if (w.neighbour.size() > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("nonlocal failure rule: more than 2^32 neighbour pairs; the radius " +
                                  std::to_string(radius) + " m is too large for this sample");
    w.offset[i + 1] = static_cast<std::uint32_t>(w.neighbour.size());
  }
  return w;
}

NonlocalStress::NonlocalStress(const ElementStore& el, const std::vector<double>& volume,
                               const std::vector<Material>& materials, double radius)
    : weights_(nonlocal_weights(el.reference_position, el.phase, volume, radius)), phase_(el.phase),
      volume_(volume) {
  for (const Material& m : materials) sigma_f_.push_back(m.sigma_f_mu_Pa);
  const std::size_t n = el.size();
  own_.assign(n, 0.0);
  average_.assign(n, 0.0);
  candidate_.assign(n, 0);
  hot_.reserve(n);
  tensor_.assign(n, Mat3::Zero());
  stamp_.assign(n, 0);
}

void NonlocalStress::trigger(const double* virial_sum, const std::vector<double>& virial_limit,
                             std::vector<Index>& triggered, ThreadTeam& team, int threads) {
  const std::size_t n = own_.size();
  if (++check_ == 0) {  // the stamps wrapped: none is current
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    check_ = 1;
  }
  // The hot elements: those whose own stress is near their phase's sigma_f. An average is a
  // convex combination, so only an element with a hot neighbour (the lists are symmetric) can
  // reach sigma_f: those are the candidates.
  hot_.clear();
  for (std::size_t e = 0; e < n; ++e) {
    own_[e] = virial_sum[e] / (6.0 * volume_[e]);
    const double f = sigma_f_[phase_[e]];
    if (std::isfinite(f) && own_[e] >= f - 1e-9 * std::fabs(f)) hot_.push_back(static_cast<Index>(e));
  }
  if (hot_.empty()) {
    ++skipped_checks_;
    return;
  }
  ++averaged_checks_;
  for (Index j : hot_)
    for (std::uint32_t k = weights_.offset[j]; k < weights_.offset[j + 1]; ++k) candidate_[weights_.neighbour[k]] = 1;
  const auto n_signed = static_cast<std::ptrdiff_t>(n);
  team.run(n_signed >= kParallelMinimum ? threads : 1, [&](std::ptrdiff_t t, std::ptrdiff_t nt) {
    for (std::ptrdiff_t e = n_signed * t / nt; e < n_signed * (t + 1) / nt; ++e) {
      if (!candidate_[e]) continue;
      const auto i = static_cast<Index>(e);
      if (weights_.alone(i)) {  // the paper's own test, with its bits
        average_[e] = own_[e];
        candidate_[e] = 1 + (virial_sum[e] >= virial_limit[e]);
      } else {
        average_[e] = weights_.average(i, own_.data());
        candidate_[e] = 1 + (average_[e] >= sigma_f_[phase_[e]]);
      }
    }
  });
  for (std::size_t e = 0; e < n; ++e) {
    averaged_elements_ += candidate_[e] != 0;
    if (candidate_[e] == 2) triggered.push_back(static_cast<Index>(e));
    candidate_[e] = 0;
  }
}

std::size_t NonlocalStress::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(weights_.offset) + bytes(weights_.neighbour) + bytes(weights_.weight) + bytes(phase_) +
         bytes(sigma_f_) + bytes(volume_) + bytes(own_) + bytes(average_) + bytes(candidate_) + bytes(hot_) + bytes(tensor_) +
         bytes(stamp_);
}

}  // namespace dem
