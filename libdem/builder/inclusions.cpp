// add_inclusions (paper section 6): random non-overlapping spherical inclusions. See inclusions.hpp.
#include "thermodem/builder/inclusions.hpp"

#include "thermodem/core/cell_grid.hpp"
#include "thermodem/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

constexpr double kMaxFraction = 0.6;
constexpr double kMaxInclusions = 2.0e6;  // estimated count above which a spec is refused

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one draw.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

// Linked cells of inclusion centres that allow moves (cells at least 2 r_max wide, so two
// overlapping spheres are always in neighbouring cells).
class InclusionCells {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  InclusionCells(const Vec3& lo, const Vec3& hi, double r_max) {
    const double span = (hi - lo).maxCoeff();
    grid_ = builder::CellGrid::make(lo, hi, std::max(2 * r_max, span / 128));
    head_.assign(grid_.size(), kNone);
  }
  const builder::CellGrid& grid() const { return grid_; }

  void insert(std::uint32_t i, const Vec3& p) {
    if (next_.size() <= i) {
      next_.resize(i + 1, kNone);
      cell_.resize(i + 1, 0);
    }
    const std::size_t c = grid_.cell_of(p);
    cell_[i] = c;
    next_[i] = head_[c];
    head_[c] = i;
  }
  void move(std::uint32_t i, const Vec3& p) {
    const std::size_t c = grid_.cell_of(p);
    if (c == cell_[i]) return;
    std::uint32_t* link = &head_[cell_[i]];
    while (*link != i) link = &next_[*link];
    *link = next_[i];
    cell_[i] = c;
    next_[i] = head_[c];
    head_[c] = i;
  }
  // Calls f(j) for every inclusion j near p until f returns false; returns false then.
  template <class F>
  bool for_each_near(const Vec3& p, F&& f) const {
    bool go = true;
    grid_.for_each_neighbour_cell(p, [&](std::size_t c) {
      for (std::uint32_t j = head_[c]; go && j != kNone; j = next_[j]) go = f(j);
    });
    return go;
  }

 private:
  builder::CellGrid grid_;
  std::vector<std::uint32_t> head_;
  std::vector<std::uint32_t> next_;
  std::vector<std::size_t> cell_;
};

class Placer {
 public:
  Placer(const Vec3& lo, const Vec3& hi, const InclusionSpec& spec)
      : lo_(lo),
        hi_(hi),
        r_min_(spec.mean_radius_m * (1 - spec.radius_spread)),
        r_max_(spec.mean_radius_m * (1 + spec.radius_spread)),
        target_(spec.volume_fraction * (hi - lo).prod()),
        rng_(spec.seed),
        cells_(lo, hi, r_max_),
        step_(0.5 * spec.mean_radius_m),
        mean_radius_(spec.mean_radius_m) {}

  std::vector<Inclusion> run() {
    while (target_ - total_ > 0) {
      if (!place_one(rng_.uniform(r_min_, r_max_))) break;
    }
    std::vector<Inclusion> out(centre_.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].centre = centre_[i];
      out[i].radius = radius_[i];
    }
    return out;
  }

 private:
  static constexpr int kShakeSweeps = 2;
  static constexpr int kSettleSteps = 3;         // pushes of a candidate out of overlaps
  static constexpr int kLastTries = 4000;        // extra centres tried for the last inclusion
  static constexpr int kMaxFailedRounds = 1000;  // shake rounds for one inclusion

  int tries_per_round() const {
    return static_cast<int>(std::max<std::size_t>(1000, centre_.size()));
  }

  Vec3 random_centre() {
    Vec3 c;
    for (int a = 0; a < 3; ++a) c[a] = rng_.uniform(lo_[a], hi_[a]);
    return c;
  }

  bool overlaps(const Vec3& c, double r, std::uint32_t skip) const {
    return !cells_.for_each_near(c, [&](std::uint32_t j) {
      if (j == skip) return true;
      const double reach = r + radius_[j];
      return (centre_[j] - c).squaredNorm() >= reach * reach;
    });
  }

  // Moves a candidate centre out of the spheres it overlaps (each pushes it away by the
  // depth of the overlap), a few times; true when it ends free of overlap. At low
  // fractions almost every candidate is free at once (centres stay uniform); near jamming
  // this finds the cavity next to the random point instead of discarding it.
  bool settle(Vec3& c, double r) const {
    for (int it = 0; it <= kSettleSteps; ++it) {
      Vec3 push = Vec3::Zero();
      bool free = true;
      cells_.for_each_near(c, [&](std::uint32_t j) {
        const Vec3 d = c - centre_[j];
        const double reach = r + radius_[j];
        const double dd = d.squaredNorm();
        if (dd >= reach * reach) return true;
        free = false;
        const double dist = std::sqrt(dd);
        if (dist > 0) push += d * ((reach - dist) / dist);
        return true;
      });
      if (free) return true;
      if (it == kSettleSteps) break;
      c += push;
      for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], lo_[a], std::nextafter(hi_[a], lo_[a]));
    }
    return false;
  }

  double volume(const Vec3& c, double r) const { return clipped_sphere_volume(c, r, lo_, hi_); }

  void add(const Vec3& c, double r, double v) {
    const auto i = static_cast<std::uint32_t>(centre_.size());
    centre_.push_back(c);
    radius_.push_back(r);
    volume_.push_back(v);
    cells_.insert(i, c);
    total_ += v;
  }

  // Radius in [r_lo, r_hi] whose clipped volume at c is `v` (volume(c, r_lo) <= v <= volume(c, r_hi)).
  double solve_radius(const Vec3& c, double r_lo, double r_hi, double v) const {
    for (int it = 0; it < 200 && r_hi - r_lo > 1e-15 * r_hi; ++it) {
      const double mid = 0.5 * (r_lo + r_hi);
      (volume(c, mid) < v ? r_lo : r_hi) = mid;
    }
    return 0.5 * (r_lo + r_hi);
  }

  // Places one inclusion of radius r (or the last one, sized to land on the target).
  // Returns false when the target is reached (nothing more to place).
  bool place_one(double r) {
    bool has_best = false;
    Vec3 best_centre = Vec3::Zero();
    double best_over = 0;
    int last_tries = 0;
    for (int round = 0;; ++round) {
      const double gap = target_ - total_;
      const int tries = tries_per_round();
      for (int t = 0; t < tries; ++t) {
        Vec3 c = random_centre();
        if (has_best) ++last_tries;
        if (!settle(c, r)) continue;
        const double v = volume(c, r);
        if (v < gap) {
          add(c, r, v);
          return true;
        }
        // This one reaches the target: shrink it onto the target when the spread allows.
        const double v_min = volume(c, r_min_);
        if (v_min <= gap) {
          const double rs = solve_radius(c, r_min_, r, gap);
          add(c, rs, volume(c, rs));
          return false;
        }
        // Even the smallest radius overshoots: look further (a sphere cut by a face or
        // an edge is smaller), remembering the candidate that overshoots least.
        if (!has_best || v_min - gap < best_over) {
          has_best = true;
          best_centre = c;
          best_over = v_min - gap;
        }
        if (last_tries >= kLastTries) break;
      }
      if (has_best && last_tries >= kLastTries) {
        // Place the best candidate at the smallest radius and narrow the other radii onto
        // the target; without a spread, the closer of: stop short by `gap`, or overshoot
        // by `best_over`.
        if (!narrow_radii(best_centre) && best_over < gap)
          add(best_centre, r_min_, volume(best_centre, r_min_));
        return false;
      }
      if (round >= kMaxFailedRounds) {
        std::ostringstream msg;
        msg << "add_inclusions: could not reach the volume fraction "
            << target_ / (hi_ - lo_).prod() << " (reached " << total_ / (hi_ - lo_).prod()
            << " with " << centre_.size() << " inclusions of mean radius " << mean_radius_
            << " m): no room for another inclusion after " << kMaxFailedRounds
            << " rounds of Monte Carlo moves; ask for a lower fraction or smaller inclusions";
        throw std::invalid_argument(msg.str());
      }
      // No pending last candidate to keep valid: make room.
      if (!has_best) shake();
    }
  }

  // Adds an inclusion of radius r_min at c and maps every radius r_i to
  // r_min + s (r_i - r_min), with one s in [0, 1] chosen so that the total lands on the
  // target (radii only shrink, so no overlap can appear; the radii stay uniform, on a
  // slightly narrower range). False (nothing added) when impossible: no spread, or even
  // s = 0 overshoots.
  bool narrow_radii(const Vec3& c) {
    if (!(r_max_ > r_min_)) return false;
    const double v = volume(c, r_min_);
    double f0 = v - target_;
    for (std::size_t i = 0; i < centre_.size(); ++i) f0 += volume(centre_[i], r_min_);
    if (f0 > 0) return false;
    add(c, r_min_, v);
    const std::vector<double> drawn = radius_;
    const auto f = [&](double s) {
      double total = -target_;
      for (std::size_t i = 0; i < drawn.size(); ++i)
        total += volume(centre_[i], r_min_ + s * (drawn[i] - r_min_));
      return total;
    };
    // Illinois regula falsi on f(s), increasing, f(0) <= 0 <= f(1).
    double a = 0, fa = f0, b = 1, fb = total_ - target_;
    double s = 1, fs = fb;
    int side = 0;
    for (int it = 0; it < 100 && fb - fa > 0 && std::abs(fs) > 1e-13 * target_; ++it) {
      s = std::clamp((a * fb - b * fa) / (fb - fa), a, b);
      fs = f(s);
      if (fs > 0) {
        b = s;
        fb = fs;
        if (side == 1) fa *= 0.5;
        side = 1;
      } else {
        a = s;
        fa = fs;
        if (side == -1) fb *= 0.5;
        side = -1;
      }
    }
    total_ = 0;
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      radius_[i] = r_min_ + s * (drawn[i] - r_min_);
      volume_[i] = volume(centre_[i], radius_[i]);
      total_ += volume_[i];
    }
    return true;
  }

  // Monte Carlo moves of every inclusion: accepted when the moved sphere overlaps nothing,
  // its centre stays in the box and the total stays below the target.
  void shake() {
    std::size_t tried = 0, accepted = 0;
    for (int sweep = 0; sweep < kShakeSweeps; ++sweep) {
      for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        ++tried;
        Vec3 c = centre_[i];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          c[a] += step_ * (2 * rng_.uniform() - 1);
          inside = inside && c[a] >= lo_[a] && c[a] < hi_[a];
        }
        if (!inside || overlaps(c, radius_[i], i)) continue;
        const double v = volume(c, radius_[i]);
        if (total_ - volume_[i] + v >= target_) continue;
        total_ += v - volume_[i];
        volume_[i] = v;
        centre_[i] = c;
        cells_.move(i, c);
        ++accepted;
      }
    }
    // Step towards ~30 % acceptance.
    const double rate = tried ? static_cast<double>(accepted) / static_cast<double>(tried) : 0;
    if (rate < 0.2) step_ *= 0.8;
    if (rate > 0.4) step_ *= 1.25;
    step_ = std::clamp(step_, 1e-4 * mean_radius_, 2 * mean_radius_);
    total_ = 0;
    for (double v : volume_) total_ += v;
  }

  Vec3 lo_, hi_;
  double r_min_, r_max_;
  double target_;  // target volume [m^3]
  Random rng_;
  InclusionCells cells_;
  double step_;
  double mean_radius_;
  std::vector<Vec3> centre_;
  std::vector<double> radius_;
  std::vector<double> volume_;  // clipped volumes
  double total_ = 0;
};

void check_spec(const SampleGeometry& sample, const InclusionSpec& spec) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("add_inclusions: " + what);
  };
  if (sample.radius.size() != sample.size())
    bad("the sample has " + std::to_string(sample.size()) + " positions but " +
        std::to_string(sample.radius.size()) + " radii");
  const Vec3 side = sample.box_max - sample.box_min;
  if (!side.allFinite() || !(side.minCoeff() > 0)) bad("the sample's box is empty");
  if (!std::isfinite(spec.mean_radius_m) || !(spec.mean_radius_m > 0))
    bad("mean_radius_m must be > 0, got " + std::to_string(spec.mean_radius_m));
  if (spec.centred_single) return;
  if (!(spec.volume_fraction >= 0 && spec.volume_fraction <= kMaxFraction))
    bad("volume_fraction must be in [0, 0.6], got " + std::to_string(spec.volume_fraction));
  if (!(spec.radius_spread >= 0 && spec.radius_spread < 1))
    bad("radius_spread must be in [0, 1), got " + std::to_string(spec.radius_spread));
  const double count = spec.volume_fraction * side.prod() / sphere_volume(spec.mean_radius_m);
  if (count > kMaxInclusions) {
    std::ostringstream msg;
    msg << "volume_fraction " << spec.volume_fraction << " with mean_radius_m "
        << spec.mean_radius_m << " needs about " << count << " inclusions in this box (at most "
        << kMaxInclusions << ")";
    bad(msg.str());
  }
}

}  // namespace

InclusionReport add_inclusions(SampleGeometry& sample, const InclusionSpec& spec) {
  check_spec(sample, spec);
  const Vec3 lo = sample.box_min, hi = sample.box_max;
  const double box_volume = (hi - lo).prod();

  InclusionReport report;
  if (spec.centred_single) {
    report.inclusions.push_back({0.5 * (lo + hi), spec.mean_radius_m, 0});
  } else if (spec.volume_fraction > 0) {
    report.inclusions = Placer(lo, hi, spec).run();
  }

  double inside = 0;
  double r_max = 0;
  for (const Inclusion& inc : report.inclusions) {
    inside += clipped_sphere_volume(inc.centre, inc.radius, lo, hi);
    r_max = std::max(r_max, inc.radius);
  }
  report.geometric_fraction = inside / box_volume;
  if (!spec.centred_single && std::abs(report.geometric_fraction - spec.volume_fraction) > 0.01) {
    std::ostringstream msg;
    msg << "add_inclusions: inclusions of mean radius " << spec.mean_radius_m
        << " m (spread " << spec.radius_spread << ") are too large for this box to land within "
        << "0.01 of the volume fraction " << spec.volume_fraction << " (best: "
        << report.geometric_fraction << ")";
    throw std::invalid_argument(msg.str());
  }
  report.target_fraction = spec.centred_single ? report.geometric_fraction : spec.volume_fraction;

  // Phases from the element centres.
  sample.phase.assign(sample.size(), Phase::matrix);
  double all_volume = 0, inclusion_volume = 0;
  if (!report.inclusions.empty()) {
    InclusionCells cells(lo, hi, r_max);
    for (std::size_t i = 0; i < report.inclusions.size(); ++i)
      cells.insert(static_cast<std::uint32_t>(i), report.inclusions[i].centre);
    for (std::size_t e = 0; e < sample.size(); ++e) {
      const Vec3& p = sample.position[e];
      cells.for_each_near(p, [&](std::uint32_t j) {
        Inclusion& inc = report.inclusions[j];
        if ((p - inc.centre).squaredNorm() < inc.radius * inc.radius) {
          sample.phase[e] = Phase::inclusion;
          ++inc.elements;
          return false;  // inclusions do not overlap: at most one holds the centre
        }
        return true;
      });
    }
  }
  std::size_t holding = 0;
  for (const Inclusion& inc : report.inclusions) holding += inc.elements > 0;
  for (std::size_t e = 0; e < sample.size(); ++e) {
    const double v = sphere_volume(sample.radius[e]);
    all_volume += v;
    if (sample.phase[e] == Phase::inclusion) {
      inclusion_volume += v;
      ++report.inclusion_elements;
    }
  }
  report.element_fraction = all_volume > 0 ? inclusion_volume / all_volume : 0;
  report.elements_per_inclusion =
      holding ? static_cast<double>(report.inclusion_elements) / static_cast<double>(holding) : 0;
  return report;
}

}  // namespace dem
