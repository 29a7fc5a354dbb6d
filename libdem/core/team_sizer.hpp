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
// others). The kept size then runs for `factor` times the round's length (its iterations at
// their sizes' scores, so that a burst inside the round does not stretch the run), the factor
// doubling from exploit_factor_min to exploit_factor_max each time a round keeps the same size
// and falling back to the minimum when it changes. Two measurement windows (trial_s,
// trial_iterations) in a row of the kept size that are `drift` slower than its score (another
// process took a core) start the next round at once, unless the kept size is the smallest
// (fewer threads are then not to be had; the periodic round still comes).
//
// What the trials cost a steady machine, two sizes, the kept one at t s per iteration, the
// losing one at 2 t (half speed). A slice measures n(x) = max(ceil(trial_iterations / slices),
// ceil(trial_s / (slices x))) iterations of x s; the round's order (k l l k k l) settles the
// losing size twice and the kept size once, so a round runs 3 n(2t) + 2 iterations of the losing
// size and 3 n(t) + 1 of the kept, R = (3 n(t) + 1) t + (3 n(2t) + 2) 2t, and the run between
// rounds lasts F R, F = exploit_factor_max once grown. Against the kept size alone, each losing
// iteration costs one kept iteration's time, so the cost is the losing iterations' share of
// all. The losing size's share of the wall time is below 1 / (1 + F) at any t (it is part of
// R), its cost at half speed below half that. With F = 160, the iteration times of the issue's
// table with a core busy (2k: 0.151 ms, 10k: 0.797 ms) and BENCHMARKS.md's 100k (14.1 ms):
//   2k:   n = 111, 56: 334 + 170 iterations, R = 102 ms: cost 0.16 % (with rounds at most 4 s
//         apart instead: 0.63 %);
//   10k:  n = 21, 11: 64 + 35 iterations, R = 107 ms: cost 0.16 % (0.68 %);
//   100k: n = 2, 2 (the iteration count bounds the slices): 7 + 8 iterations, R = 324 ms: cost
//         0.22 % (2.7 %); 1M at 150 ms: the same 0.22 % (19 %).
// The price: a freed core (kept the smallest size, the larger now faster) shows only in the
// next round, at most F R + R' after it (R' the round then): 16 s at 2k and 10k, 52 s at 100k,
// 9 min at 1M, in each about 3,700 iterations of a large sample (R is then 23 kept-iteration
// times). A run of that size lasts tens of thousands of iterations (34,456 for a 100k undamaged
// run, 8 to 30 minutes here), so a load change costs at most a few percent of such a run,
// once, while a fixed cap in seconds would cost every large run its trials all the time. A kept
// size that slows (a core taken) is left at once by the drift rule, however long the run.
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
    double exploit_factor_max = 160;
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
  std::vector<int> round_n_;          // per candidate: its iterations in the round so far
  double exploit_left_s_ = 0;
  double exploit_factor_ = 0;
  std::size_t rounds_ = 0;
};

}  // namespace dem
