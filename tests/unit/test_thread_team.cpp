// The engine's thread team: its adaptive spin bound, and runs and barriers on changing sizes.
#include "thermodem/core/thread_team.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <thread>
#include <vector>

using namespace dem;

TEST_CASE("a wait that had to sleep halves the spin bound; one a spin ended raises it to cover twice that spin",
          "[threads]") {
  using T = ThreadTeam;
  constexpr std::uint32_t max = T::kSpinLimit, floor = T::kSpinFloor;
  // Spinning lost: halved, never below the floor.
  CHECK(T::next_spin_limit(max, true, max) == max / 2);
  std::uint32_t limit = max;
  for (int k = 0; k < 20; ++k) limit = T::next_spin_limit(limit, true, limit);
  CHECK(limit == floor);
  // A spin that ended the wait: the bound covers twice it (and the floor), never beyond kSpinLimit,
  // and is not lowered by a short spin.
  CHECK(T::next_spin_limit(floor, false, 100) == 2 * 100 + floor);
  CHECK(T::next_spin_limit(floor, false, 1500) == max);
  CHECK(T::next_spin_limit(max, false, 3) == max);
  CHECK(T::next_spin_limit(500, false, 0) == 500);
  // Alternating long waits (they sleep) and short ones (ended after 40 pauses): the bound settles
  // where the short ones still end by spinning, at 2 x 40 + floor, and halves once per long wait.
  limit = max;
  for (int k = 0; k < 50; ++k) {
    limit = T::next_spin_limit(limit, true, limit);
    REQUIRE(40 < limit);  // the short wait still ends inside the bound
    limit = T::next_spin_limit(limit, false, 40);
  }
  CHECK(limit == 2 * 40 + floor);
}

TEST_CASE("a team's runs and barriers give each member its part on every size, through spins and sleeps",
          "[threads]") {
  ThreadTeam team;
  std::vector<long> out(8);
  for (int round = 0; round < 40; ++round) {
    const int nt = 1 + round % 4;
    std::fill(out.begin(), out.end(), 0);
    team.run(nt, [&](int t, int n) {  // (no Catch macros here: the body runs on workers and must not throw)
      out[static_cast<std::size_t>(t)] = t + 1;
      team.barrier();
      // After the barrier every member sees every other's write.
      long sum = 0;
      for (int k = 0; k < n; ++k) sum += out[static_cast<std::size_t>(k)];
      team.barrier();
      out[static_cast<std::size_t>(t)] = sum;
    });
    for (int t = 0; t < nt; ++t) CHECK(out[static_cast<std::size_t>(t)] == nt * (nt + 1) / 2);
    // Now and then a pause long enough that the waiting workers give up spinning and sleep.
    if (round % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

TEST_CASE("a team's chunk jobs run every chunk once, on a member of the job, through spins and sleeps",
          "[threads]") {
  ThreadTeam team;
  std::vector<int> runs(64), member(64);
  for (int round = 0; round < 60; ++round) {
    const int nt = 1 + round % 4;
    const std::size_t chunks = static_cast<std::size_t>(round % 9);  // 0 and 1 too
    std::fill(runs.begin(), runs.end(), 0);
    std::fill(member.begin(), member.end(), -1);
    team.for_chunks(nt, chunks, [&](std::size_t c, int t) {  // (no Catch macros: runs on workers)
      ++runs[c];
      member[c] = t;
    });
    // Every write of the job is seen once it has returned.
    for (std::size_t c = 0; c < runs.size(); ++c) {
      INFO("round " << round << ", chunk " << c);
      CHECK(runs[c] == (c < chunks ? 1 : 0));
      if (c < chunks) CHECK((member[c] >= 0 && member[c] < nt));
    }
    // Runs and chunk jobs share the workers.
    if (round % 5 == 0) team.run(nt, [&](int t, int) { runs[static_cast<std::size_t>(t)] = 7; });
    if (round % 7 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  CHECK_THROWS_WITH(team.for_chunks(2, ThreadTeam::kMaxChunks + 1, [](std::size_t, int) {}),
                    "ThreadTeam::for_chunks: 65536 chunks, at most 65535");
}
