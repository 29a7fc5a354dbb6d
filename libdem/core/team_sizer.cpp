#include "thermodem/core/team_sizer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dem {

TeamSizer TeamSizer::fixed(int size) {
  if (size < 1) throw std::invalid_argument("thread team: a fixed size must be >= 1, got " + std::to_string(size));
  TeamSizer s;
  s.candidates_ = {size};
  s.score_ = {0.0};
  return s;
}

TeamSizer TeamSizer::adaptive(int max_size, const Policy& policy) {
  if (max_size < 1)
    throw std::invalid_argument("thread team: the largest size must be >= 1, got " + std::to_string(max_size));
  TeamSizer s;
  s.policy_ = policy;
  s.candidates_.clear();
  for (int c = 1; c < max_size; c *= 2) s.candidates_.push_back(c);
  s.candidates_.push_back(max_size);
  s.score_.assign(s.candidates_.size(), 0.0);
  s.slice_means_.assign(s.candidates_.size(), {});
  s.round_n_.assign(s.candidates_.size(), 0);
  s.current_ = s.candidates_.size() - 1;
  s.best_ = s.current_;
  s.exploit_factor_ = policy.exploit_factor_min;
  s.start_round();
  s.settle_left_ = policy.settle_iterations;  // the first iteration starts the workers
  return s;
}

void TeamSizer::clear_window() {
  window_s_ = 0;
  window_n_ = 0;
}

// Whether the window holds 1 / part of a trial (a slice: part = slices; an exploit window: 1).
bool TeamSizer::window_full(int part) const {
  return window_n_ * part >= policy_.trial_iterations && window_s_ * part >= policy_.trial_s;
}

// The slices: the current size first (it needs no settling), then the others ascending, and
// back again, `slices` passes (a size that ends one pass and starts the next settles once).
void TeamSizer::start_round() {
  mode_ = Mode::trial;
  std::vector<std::size_t> pass{current_};
  for (std::size_t c = 0; c < candidates_.size(); ++c)
    if (c != current_) pass.push_back(c);
  order_.clear();
  for (int p = 0; p < std::max(1, policy_.slices); ++p) {
    if (p % 2 == 0) order_.insert(order_.end(), pass.begin(), pass.end());
    else order_.insert(order_.end(), pass.rbegin(), pass.rend());
  }
  for (auto& m : slice_means_) m.clear();
  std::fill(round_n_.begin(), round_n_.end(), 0);
  trial_ = 0;
  settle_left_ = 0;
  drifted_windows_ = 0;
  clear_window();
}

void TeamSizer::next_trial() {
  slice_means_[current_].push_back(window_s_ / window_n_);
  clear_window();
  if (++trial_ == order_.size()) {
    finish_round();
    return;
  }
  if (order_[trial_] != current_) settle_left_ = policy_.settle_iterations;
  current_ = order_[trial_];
}

// Scores each size (the median of its slices), keeps the fastest (a larger one only when it
// beats the smaller by switch_margin) and sets the length of its run: `factor` times the round's
// iterations at their sizes' scores (a burst inside the round does not stretch the run).
void TeamSizer::finish_round() {
  double round_s = 0;
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    std::vector<double>& m = slice_means_[c];
    std::sort(m.begin(), m.end());
    const std::size_t h = m.size() / 2;
    score_[c] = m.size() % 2 ? m[h] : 0.5 * (m[h - 1] + m[h]);
    round_s += static_cast<double>(round_n_[c]) * score_[c];
  }
  std::size_t best = 0;
  for (std::size_t c = 1; c < candidates_.size(); ++c)
    if (score_[c] < score_[best] * (1.0 - policy_.switch_margin)) best = c;
  exploit_factor_ = best == best_ && rounds_ > 0
                        ? std::min(2.0 * exploit_factor_, policy_.exploit_factor_max)
                        : policy_.exploit_factor_min;
  best_ = best;
  ++rounds_;
  const bool switched = current_ != best;
  current_ = best;
  mode_ = Mode::exploit;
  exploit_left_s_ = exploit_factor_ * round_s;
  settle_left_ = switched ? policy_.settle_iterations : 0;
}

void TeamSizer::record(double seconds) {
  if (!adapts()) return;
  if (mode_ == Mode::trial) ++round_n_[current_];
  else exploit_left_s_ -= seconds;
  if (settle_left_ > 0) {
    --settle_left_;
    return;
  }
  window_s_ += seconds;
  ++window_n_;
  if (mode_ == Mode::trial) {
    if (window_full(std::max(1, policy_.slices))) next_trial();
    return;
  }
  if (window_full(1)) {
    const bool drifted = best_ > 0 && window_s_ / window_n_ > score_[best_] * (1.0 + policy_.drift);
    drifted_windows_ = drifted ? drifted_windows_ + 1 : 0;
    clear_window();
    if (drifted_windows_ >= 2) {
      start_round();
      return;
    }
  }
  if (exploit_left_s_ <= 0) start_round();
}

}  // namespace dem
