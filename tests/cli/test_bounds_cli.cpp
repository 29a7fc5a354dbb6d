// `thermodem bounds`: JSON output and bad input (exit code 2).
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace dem::testing;
using Catch::Contains;

TEST_CASE("thermodem bounds prints one JSON object for one fraction", "[cli][bounds]") {
  const auto dir = scratch_dir("bounds-json");
  const CliResult r = run_cli("bounds --fraction 0.3 --json", dir);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.is_object());
  for (const char* key : {"fraction", "K_lower_Pa", "K_upper_Pa", "G_lower_Pa", "G_upper_Pa", "E_lower_Pa",
                          "E_upper_Pa", "alpha_lower_per_K", "alpha_upper_per_K", "selsing_pressure_per_K_Pa",
                          "selsing_pressure_Pa"}) {
    INFO(key);
    REQUIRE(j.contains(key));
    CHECK(j[key].is_number());
  }
  CHECK(j["fraction"].get<double>() == 0.3);
  CHECK(j["E_lower_Pa"].get<double>() <= j["E_upper_Pa"].get<double>());
  CHECK(j["alpha_lower_per_K"].get<double>() <= j["alpha_upper_per_K"].get<double>());
  // Default 430 K cooling of Table 1's glass matrix and alumina sphere, eq. (2):
  // p = (alpha_m - alpha_i) dT / ((1 + nu_m) / (2 E_m) + (1 - 2 nu_i) / E_i) = 170.79 MPa.
  const double p = (11.6e-6 - 7.6e-6) * 430.0 / ((1 + 0.23) / (2 * 72e9) + (1 - 2 * 0.24) / 340e9);
  CHECK(j["selsing_pressure_Pa"].get<double>() == Approx(p).epsilon(1e-12));
  CHECK(j["selsing_pressure_Pa"].get<double>() ==
        Approx(430.0 * j["selsing_pressure_per_K_Pa"].get<double>()).epsilon(1e-12));
}

TEST_CASE("thermodem bounds without a fraction prints a JSON array over 0 to 0.45", "[cli][bounds]") {
  const auto dir = scratch_dir("bounds-table");
  const CliResult r = run_cli("bounds --json", dir);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 10);
  CHECK(j.front()["fraction"].get<double>() == 0.0);
  CHECK(j.back()["fraction"].get<double>() == Approx(0.45));
  CHECK(j.front()["E_lower_Pa"].get<double>() == 72e9);
}

TEST_CASE("thermodem bounds rejects bad input with exit code 2", "[cli][bounds]") {
  const auto dir = scratch_dir("bounds-bad");
  SECTION("fraction above 1") {
    const CliResult r = run_cli("bounds --fraction 1.5", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("fraction"));
  }
  SECTION("Poisson ratio of 0.5") {
    const CliResult r = run_cli("bounds --fraction 0.3 --matrix-nu 0.5", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("matrix-nu"));
  }
  SECTION("negative Young modulus") {
    const CliResult r = run_cli("bounds --inclusion-E -1e9", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("inclusion-E"));
  }
}
