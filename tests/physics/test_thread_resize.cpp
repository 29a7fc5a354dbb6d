// The engine's team may change its size at any iteration (TeamSizer, Engine::set_threads and
// pin_threads): a run resized along the way keeps every bit of the fixed-size run.
#include "support/engine_compare.hpp"
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <random>

using namespace dem;
using dem::testing::check_same_state;

TEST_CASE("a team resized at a third and two thirds of the run leaves every bit of the fixed-size run",
          "[threads][determinism]") {
  constexpr std::size_t kIterations = 300;
  const auto fixed = testing::shaken_lattice(1);
  fixed->iterate(kIterations);
  REQUIRE(fixed->broken_bonds() > 0);  // the breaks are part of what must agree
  for (const auto& sizes : {std::vector<int>{2, 3, 1}, std::vector<int>{1, 2, 4}, std::vector<int>{3, 1, 2}}) {
    INFO("sizes " << sizes[0] << ", " << sizes[1] << ", " << sizes[2]);
    const auto resized = testing::shaken_lattice(1);
    resized->pin_threads(sizes[0]);
    resized->iterate(kIterations / 3);
    resized->pin_threads(sizes[1]);
    CHECK(resized->threads() == sizes[1]);
    resized->iterate(kIterations / 3);
    resized->pin_threads(sizes[2]);
    resized->iterate(kIterations - 2 * (kIterations / 3));
    check_same_state(*fixed, *resized);
  }
}

TEST_CASE("a team sized by measurement (threads 0) gives the fixed-size run's bits, whatever it chose",
          "[threads][determinism]") {
  // ctest runs the tests with OMP_NUM_THREADS=1, which would leave the sizer one size: up to 2 here.
  const int omp_before = omp_get_max_threads();
  omp_set_num_threads(2);
  const auto adaptive = testing::shaken_lattice(0);
  omp_set_num_threads(omp_before);
  REQUIRE(adaptive->team_sizer().adapts());
  // At least one round (both sizes tried, one kept) and a few hundred iterations; how many
  // depends on the machine's speed, so the fixed run follows the adaptive one's count.
  adaptive->iterate(200);
  while (adaptive->team_sizer().rounds() < 2 && adaptive->iteration() < 20000) adaptive->iterate(20);
  CHECK(adaptive->team_sizer().rounds() >= 2);
  const auto fixed = testing::shaken_lattice(2);
  fixed->iterate(adaptive->iteration());
  check_same_state(*fixed, *adaptive);
}

TEST_CASE("threads N means at most N, as many as measure fastest; 1 is one thread; pinned is exactly N",
          "[threads]") {
  const auto e = testing::shaken_lattice(3);
  CHECK(e->team_sizer().candidates() == std::vector<int>{1, 2, 3});
  CHECK(e->threads() == 3);  // it starts on the bound
  CHECK(e->requested_threads() == 3);
  e->set_threads(1);
  CHECK_FALSE(e->team_sizer().adapts());
  CHECK(e->threads() == 1);
  e->pin_threads(3);
  CHECK_FALSE(e->team_sizer().adapts());
  e->iterate(50);
  CHECK(e->threads() == 3);
  CHECK_THROWS_AS(e->pin_threads(0), std::invalid_argument);
  CHECK_THROWS_AS(e->set_threads(-1), std::invalid_argument);
}
