// core/master_time.hpp: master times that differ by the round-off of a sum of steps are the
// same time, and a schedule's last step lands on its end.
#include "thermodem/core/master_time.hpp"

#include <catch2/catch.hpp>

#include <cstddef>

TEST_CASE("master times: a sum of steps equals its product to within the tolerance, a step apart they differ",
          "[master_time]") {
  double t = 0;
  for (int k = 0; k < 10; ++k) t += 0.1;
  REQUIRE(t != 1.0);  // 0.1 is not a double: the sum misses 1 by round-off
  CHECK(dem::same_master_time(t, 1.0, 0.1));
  CHECK_FALSE(dem::same_master_time(t, 1.1, 0.1));
  // At 1e6 s the tolerance is 1e-9 of the time, 1e-3 s (the round-off of a sum of a million
  // steps there is about 1e-7 s): 1e-4 s apart is the same time, 2e-3 s apart is not.
  const double late = 1e6;
  CHECK(dem::same_master_time(late + 1e-4, late, 1e-3));
  CHECK_FALSE(dem::same_master_time(late + 2e-3, late, 1e-3));
  CHECK(dem::master_time_tolerance(1e-3, 0) == 1e-9);  // at least 1e-9 s
}

TEST_CASE("master times: steps of 0.1 s from 0 to 1 s take ten steps and land on 1 s exactly", "[master_time]") {
  double t = 0;
  std::size_t steps = 0;
  while (t < 1.0 && !dem::same_master_time(t, 1.0, 0.1)) {
    t = dem::next_master_time(t, 0.1, 1.0);
    ++steps;
  }
  CHECK(steps == 10);
  CHECK(t == 1.0);
  // A step that would pass the end is cut to it; one well short of it is not.
  CHECK(dem::next_master_time(0.95, 0.1, 1.0) == 1.0);
  CHECK(dem::next_master_time(0.5, 0.1, 1.0) == 0.5 + 0.1);
}
