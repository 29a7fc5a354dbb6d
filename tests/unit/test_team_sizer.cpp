// The team's size chosen by measurement (TeamSizer), against synthetic iteration times: no
// clock, so every decision here is deterministic.
#include "thermodem/core/team_sizer.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>

using namespace dem;

namespace {

// Seconds per iteration of each team size on a machine; `at` may change with the simulated time.
using Machine = std::function<double(int size, double now_s)>;

struct Run {
  double wall_s = 0;                     // simulated
  std::uint64_t iterations = 0;
  std::map<int, std::uint64_t> by_size;  // iterations run on each size
};

// Feeds `sizer` the machine's times until `until_s` of simulated time; a jitter of +-`jitter`
// (a fixed linear congruential sequence) stands for a shared machine's noise.
Run drive(TeamSizer& sizer, const Machine& machine, double until_s, double jitter = 0, double start_s = 0) {
  Run r;
  r.wall_s = start_s;
  std::uint64_t lcg = 12345;
  while (r.wall_s < until_s) {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    const double u = static_cast<double>(lcg >> 11) * 0x1.0p-53 * 2.0 - 1.0;  // in [-1, 1)
    const int size = sizer.size();
    const double t = machine(size, r.wall_s) * (1.0 + jitter * u);
    sizer.record(t);
    r.wall_s += t;
    ++r.iterations;
    ++r.by_size[size];
  }
  r.wall_s -= start_s;
  return r;
}

// A two-core machine: seconds per iteration on 1 and 2 threads.
Machine two_cores(double one, double two) {
  return [=](int size, double) { return size == 1 ? one : two; };
}

// The time the run took against the same iterations on the best fixed size.
double cost_against_best(const Run& r, double best_s_per_iteration) {
  return r.wall_s / (static_cast<double>(r.iterations) * best_s_per_iteration);
}

}  // namespace

TEST_CASE("the team sizer tries 1, 2, 4 ... and the largest size, starting with the largest", "[threads]") {
  CHECK(TeamSizer::adaptive(1).candidates() == std::vector<int>{1});
  CHECK_FALSE(TeamSizer::adaptive(1).adapts());
  CHECK(TeamSizer::adaptive(2).candidates() == std::vector<int>{1, 2});
  CHECK(TeamSizer::adaptive(6).candidates() == std::vector<int>{1, 2, 4, 6});
  CHECK(TeamSizer::adaptive(8).candidates() == std::vector<int>{1, 2, 4, 8});
  CHECK(TeamSizer::adaptive(6).size() == 6);
  TeamSizer fixed = TeamSizer::fixed(3);
  CHECK_FALSE(fixed.adapts());
  fixed.record(1.0);
  CHECK(fixed.size() == 3);
  CHECK_THROWS_WITH(TeamSizer::fixed(0), "thread team: a fixed size must be >= 1, got 0");
  CHECK_THROWS_WITH(TeamSizer::adaptive(0), "thread team: the largest size must be >= 1, got 0");
}

TEST_CASE("the team sizer keeps the faster size, quiet or with a core busy, within 10 % of the best fixed size",
          "[threads]") {
  // The table: iterations/s quiet 1 and 2 threads, one core busy 1 and 2 threads.
  struct Case {
    const char* what;
    double one, two;  // seconds per iteration
  };
  const Case cases[] = {
      {"2,000 elements, quiet", 1 / 6569.0, 1 / 8457.0},
      {"2,000 elements, one core busy", 1 / 6606.0, 1 / 2458.0},
      {"10,000 elements, quiet", 1 / 1279.0, 1 / 1918.0},
      {"10,000 elements, one core busy", 1 / 1255.0, 1 / 857.0},
      {"100,000 elements, one core busy (slow iterations)", 1 / 120.0, 1 / 60.0},
  };
  for (const Case& c : cases) {
    for (const double jitter : {0.0, 0.3}) {
      INFO(c.what << ", jitter " << jitter);
      TeamSizer sizer = TeamSizer::adaptive(2);
      const Run r = drive(sizer, two_cores(c.one, c.two), 120.0, jitter);
      const int best = c.one < c.two ? 1 : 2;
      CHECK(sizer.kept() == best);
      CHECK(r.by_size.at(best) > 0.95 * static_cast<double>(r.iterations));
      // The target: within 10 % of the best fixed size; the trials of the losing size are what it costs.
      CHECK(cost_against_best(r, std::min(c.one, c.two)) < 1.10);
    }
  }
}

TEST_CASE("a burst of another process during a round does not decide it: the slices alternate, their median counts",
          "[threads]") {
  // 2 threads faster (0.6 ms against 1 ms), but the machine 3 times slower for the first 40 ms
  // of the round: most of one size's share of a 100 ms round. Cut into slices of 50 / 3 ms (2 1,
  // 1 2, 2 1), the burst holds 2's first slice, 1's first and part of its second: 2's median
  // slice is clean (0.6 ms), 1's about 1.1 ms. (One 50 ms window per size, 2's first, would score
  // 2 at about 1.2 ms against 1's clean 1 ms, and keep 1 for the next ten round lengths.)
  const TeamSizer::Policy policy;
  TeamSizer sizer = TeamSizer::adaptive(2, policy);
  const Machine burst = [](int size, double now) { return (size == 1 ? 1e-3 : 0.6e-3) * (now < 0.04 ? 3.0 : 1.0); };
  double now = 0;
  while (sizer.rounds() == 0) {
    const double t = burst(sizer.size(), now);
    sizer.record(t);
    now += t;
  }
  CHECK(sizer.kept() == 2);
  // A burst that outlasts the round's slices of a size does decide it: 2 three times slower
  // throughout, 1 clean.
  TeamSizer loaded = TeamSizer::adaptive(2, policy);
  drive(loaded, two_cores(1e-3, 1.8e-3), 1.0);
  CHECK(loaded.kept() == 1);
}

TEST_CASE("the team sizer prefers fewer threads when the sizes tie", "[threads]") {
  TeamSizer sizer = TeamSizer::adaptive(4);
  // 2 and 4 threads 1 % faster than 1: within the switch margin (3 %), so 1 is kept.
  const Run r = drive(sizer, [](int size, double) { return size == 1 ? 1e-3 : 0.99e-3; }, 30.0);
  CHECK(sizer.kept() == 1);
  CHECK(r.by_size.at(1) > 0.9 * static_cast<double>(r.iterations));
  // With 4 threads clearly fastest, 4.
  TeamSizer wide = TeamSizer::adaptive(4);
  drive(wide, [](int size, double) { return 1e-3 / size; }, 5.0);
  CHECK(wide.kept() == 4);
}

namespace {

// The policy's arithmetic (team_sizer.hpp): the iterations a slice measures of a size that takes
// `x` s per iteration.
int slice_iterations(const TeamSizer::Policy& p, double x) {
  const int by_count = (p.trial_iterations + p.slices - 1) / p.slices;
  return std::max(by_count, static_cast<int>(std::ceil(p.trial_s / (p.slices * x))));
}

// A round of two sizes on a steady machine, from the kept size (at `kept_s` per iteration) to
// the other (`other_s`): the slices alternate k o, o k, ..., so the other size settles
// ceil(slices / 2) times and the kept one floor(slices / 2) times, one iteration each.
struct RoundOfTwo {
  double other_s;  // the other size's time in the round
  double total_s;
};
RoundOfTwo round_of_two(const TeamSizer::Policy& p, double kept_s, double other_s) {
  const double other = (p.slices * slice_iterations(p, other_s) + (p.slices + 1) / 2) * other_s;
  const double kept = (p.slices * slice_iterations(p, kept_s) + p.slices / 2) * kept_s;
  return {other, other + kept};
}

// The rounds whose factor is below exploit_factor_max: it doubles from the minimum.
int ramp_rounds(const TeamSizer::Policy& p) {
  return static_cast<int>(std::ceil(std::log2(p.exploit_factor_max / p.exploit_factor_min)));
}

}  // namespace

TEST_CASE("the team sizer leaves a size when a core gets busy, and comes back when it is free again", "[threads]") {
  const TeamSizer::Policy policy;
  // Quiet for 600 s (long enough for the run between rounds to grow to its longest), then a core
  // busy for 600 s, then quiet again.
  constexpr double kBusyFrom = 600, kBusyTo = 1200;
  const double one = 1e-3, two_quiet = 0.6e-3, two_busy = 2.7e-3;
  const Machine machine = [=](int size, double now) {
    const bool busy = now >= kBusyFrom && now < kBusyTo;
    if (size == 1) return one;
    return busy ? two_busy : two_quiet;
  };
  TeamSizer sizer = TeamSizer::adaptive(2, policy);
  drive(sizer, machine, kBusyFrom);
  REQUIRE(sizer.size() == 2);
  // The windows of the busy machine at 2 threads are drift slower than its trial: after two of
  // them (and the one the load arrived in) a round, of 2 x slices slices of trial_s / slices.
  // Each window and slice lasts at most one iteration (2.7 ms) more, and the round settles at
  // most 2 x slices times, one iteration each. However long the kept size's run had grown.
  const double it = two_busy;
  const double react_s = 3 * (policy.trial_s + it) + 2 * policy.trial_s + 4 * policy.slices * it;
  drive(sizer, machine, kBusyFrom + react_s, 0, kBusyFrom);
  CHECK(sizer.size() == 1);
  drive(sizer, machine, kBusyTo, 0, kBusyFrom + react_s);
  REQUIRE(sizer.size() == 1);
  // Free again: nothing drifts at 1 thread, so the next periodic round finds 2 threads faster: at
  // most the longest run (exploit_factor_max busy rounds, one iteration more) and the round then
  // away (team_sizer.hpp).
  const double notice_s = policy.exploit_factor_max * round_of_two(policy, one, two_busy).total_s + one +
                          round_of_two(policy, one, two_quiet).total_s;
  drive(sizer, machine, kBusyTo + notice_s, 0, kBusyTo);
  CHECK(sizer.size() == 2);
}

TEST_CASE("a steady machine pays for the losing size's trials less than 1 / (1 + exploit_factor_max) of its time",
          "[threads]") {
  // The kept size at t s per iteration, the losing one at half speed; t as team_sizer.hpp's
  // figures (2k, 10k with a core busy, 100k, 1M), the kept size 1 (a core busy) or 2 (quiet).
  const TeamSizer::Policy policy;
  const double f = policy.exploit_factor_max;
  for (const double t : {1 / 6606.0, 1 / 1255.0, 1 / 71.0, 0.15}) {
    for (const int kept : {1, 2}) {
      INFO("t = " << t << " s, kept " << kept);
      const double losing_t = 2 * t;
      const RoundOfTwo round = round_of_two(policy, t, losing_t);
      // Once the factor has grown, each round of R is followed by at least f R on the kept size;
      // before, ramp_rounds rounds come sooner, and the run may end inside one more: the losing
      // size's share of a run of D is at most L / ((1 + f) R) + (ramp + 1) L / D.
      const double d = 20 * (1 + f) * round.total_s;
      const double steady = round.other_s / ((1 + f) * round.total_s);
      const double bound = steady + (ramp_rounds(policy) + 1) * round.other_s / d;
      CHECK(steady < 1 / (1 + f));
      TeamSizer sizer = TeamSizer::adaptive(2, policy);
      const Run r = drive(sizer, kept == 1 ? two_cores(t, losing_t) : two_cores(losing_t, t), d);
      REQUIRE(sizer.kept() == kept);
      const auto losing_n = r.by_size.count(3 - kept) ? r.by_size.at(3 - kept) : 0;
      const double share = static_cast<double>(losing_n) * losing_t / r.wall_s;
      CHECK(share <= bound);
      // Each losing iteration costs one kept iteration more: the run against the kept size alone
      // is 1 / (1 - share / 2) as long. The policy's aim: under 0.5 % once grown.
      CHECK(cost_against_best(r, t) <= 1 / (1 - bound / 2) * (1 + 1e-12));
      CHECK(steady / 2 < 0.005);
    }
  }
}

namespace {

// Drives `sizer` on `machine` until its next round ends (the kept size's run then starts with an
// empty measurement window).
void to_next_round(TeamSizer& sizer, const Machine& machine) {
  const std::size_t r = sizer.rounds();
  double now = 0;
  while (sizer.rounds() == r) {
    const double t = machine(sizer.size(), now);
    sizer.record(t);
    now += t;
  }
}

// `seconds` of iterations of `each` seconds; the rounds finished meanwhile.
std::size_t feed(TeamSizer& sizer, double each, double seconds) {
  const std::size_t r = sizer.rounds();
  for (double t = 0; t < seconds; t += each) sizer.record(each);
  return sizer.rounds() - r;
}

}  // namespace

TEST_CASE("one slow window starts no round, two in a row do, unless the kept size is the smallest", "[threads]") {
  const TeamSizer::Policy policy;  // windows of trial_s = 50 ms; drift 25 %
  const Machine quiet = two_cores(1e-3, 0.6e-3);
  TeamSizer sizer = TeamSizer::adaptive(2, policy);
  to_next_round(sizer, quiet);
  to_next_round(sizer, quiet);
  REQUIRE(sizer.kept() == 2);
  // The kept size's run lasts 20 round lengths (0.1 s each) now: a 60 ms window at half speed,
  // then 0.5 s as before, and no round.
  CHECK(feed(sizer, 1.2e-3, 0.06) == 0);
  CHECK(feed(sizer, 0.6e-3, 0.5) == 0);
  // Two slow windows in a row: a round at once (its two trials take about 0.15 s here).
  CHECK(feed(sizer, 1.2e-3, 0.12) == 0);
  CHECK(feed(sizer, 1.2e-3, 0.2) == 1);

  // 1 thread kept with a core busy, then that size twice as slow for 0.5 s (within the kept
  // size's run): fewer threads are not to be had, so no round.
  const Machine busy = two_cores(1e-3, 2.7e-3);
  TeamSizer loaded = TeamSizer::adaptive(2, policy);
  to_next_round(loaded, busy);
  to_next_round(loaded, busy);
  REQUIRE(loaded.kept() == 1);
  CHECK(feed(loaded, 2e-3, 0.5) == 0);
}
