// The size of the engine's thread team, at most the count asked (threads: N; 0: all CPUs),
// chosen by measurement: a result is bit-identical on any team size (the split changes who
// computes, never the order of a sum), so the size may change at any iteration. Why a count
// asked is only an upper bound: on a machine where another process holds a core, a member the
// OS deschedules inside a chunk of a job stalls the job's end for the other process's time
// slice (milliseconds; chunks of work are tens to hundreds of microseconds), however fine the
// chunks and whoever takes the chunks not yet claimed, and the member contributes about a slice
// of work between such stalls: two threads then run about as fast as one, often slower, and
// only a measurement tells which (BENCHMARKS.md, "Threads sized by measurement").
//
// A round tries each candidate size (1, 2, 4, ... and the maximum) for at least trial_s seconds
// and trial_iterations iterations, cut into `slices` slices that alternate between the sizes,
// forth and back (with two sizes: A B, B A, A B), so that a burst of another process, or a drift
// of the machine's speed, falls on every size alike; the first iterations after a change of size
// (settle_iterations) are not measured (a new size rebuilds the bond pass's plan and wakes
// workers). A size's score is the median of its slices' mean times per iteration (one disturbed
// slice does not decide), and the round keeps the size of least score; a larger size must beat
// a smaller one by switch_margin (so a tie goes to fewer threads, which leaves the cores to
// others). The kept size then runs for `factor` times the round's length (at most
// exploit_max_s), the factor doubling from exploit_factor_min to exploit_factor_max each time a
// round keeps the same size and falling back to the minimum when it changes, so that a steady
// machine pays for fewer trials of the losing sizes. Two measurement windows (trial_s,
// trial_iterations) in a row of the kept size that are `drift` slower than its score (another
// process took a core) start the next round at once, unless the kept size is the smallest
// (fewer threads are then not to be had; the periodic round still comes).
//
// The sizer holds no clock: the engine gives it each iteration's wall time, and a test gives
// it synthetic times.
#pragma once

#include <cstddef>
#include <vector>

namespace dem {

class TeamSizer {
 public:
  struct Policy {
    double trial_s = 0.05;
    int trial_iterations = 5;
    int slices = 3;
    int settle_iterations = 1;
    double switch_margin = 0.03;
    double exploit_factor_min = 10;
    double exploit_factor_max = 80;
    double exploit_max_s = 4.0;
    double drift = 0.25;
  };

  // A fixed size of 1.
  TeamSizer() = default;
  // A fixed size, `size` >= 1.
  static TeamSizer fixed(int size);
  // Chooses among the candidate sizes up to `max_size` (>= 1; 1: fixed at 1), starting with
  // `max_size`.
  static TeamSizer adaptive(int max_size, const Policy& policy);
  static TeamSizer adaptive(int max_size) { return adaptive(max_size, Policy{}); }

  // The size to run the next iteration on.
  int size() const { return candidates_[current_]; }
  // Whether the size is chosen by measurement (record() changes it).
  bool adapts() const { return candidates_.size() > 1; }
  // The wall time of the iteration just run on size() [s].
  void record(double seconds);

  const std::vector<int>& candidates() const { return candidates_; }
  // Rounds finished so far, and the size the last one kept.
  std::size_t rounds() const { return rounds_; }
  int kept() const { return candidates_[best_]; }

 private:
  enum class Mode { trial, exploit };
  void start_round();
  void next_trial();
  void finish_round();
  void clear_window();
  bool window_full(int part) const;

  Policy policy_;
  std::vector<int> candidates_{1};
  std::vector<double> score_;         // per candidate: its score in the last round [s per iteration]
  std::vector<std::vector<double>> slice_means_;  // per candidate: the round's slices so far
  std::vector<std::size_t> order_;    // the round's slices: the candidate of each, in turn
  std::size_t current_ = 0;           // index into candidates_
  std::size_t trial_ = 0;             // index into order_
  std::size_t best_ = 0;              // the size kept by the last round
  Mode mode_ = Mode::trial;
  int settle_left_ = 0;
  double window_s_ = 0;
  int window_n_ = 0;
  int drifted_windows_ = 0;           // windows in a row of the kept size drift slower than its trial
  double round_s_ = 0;                // wall time of the round so far
  double exploit_left_s_ = 0;
  double exploit_factor_ = 0;
  std::size_t rounds_ = 0;
};

}  // namespace dem
