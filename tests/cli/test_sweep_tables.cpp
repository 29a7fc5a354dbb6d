// table.csv's statistics over the seeds: a column every run of a group shares (the bounds, the
// counts) has its value as the mean and an sd of exactly 0, not the round-off of a sum; and the
// closing line's rate is over the runs the invocation ran.
#include "support/sweep.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

double number(const std::string& field) { return std::stod(field); }

}  // namespace

TEST_CASE("table.csv: a column with the same value in every run of a group has an sd of exactly 0, and a sweep "
          "of kept runs prints no rate",
          "[cli][sweep][slow]") {
  const fs::path dir = scratch_dir("sweep-sd");
  write_tiny_study(dir, "vary: {seed: [1, 2, 3]}\n");
  const CliResult first = run_ok("sweep sweep.yaml --out out --jobs 2", dir);
  CHECK_THAT(first.out, Contains("iterations/s per run on average (3 runs not resumed)"));
  // Again: every run kept, none run; their iterations were not done now, so no rate.
  const CliResult again = run_ok("sweep sweep.yaml --out out --jobs 2", dir);
  CHECK_THAT(again.out, Contains("3 finished before (kept), 0 to run"));
  CHECK_THAT(again.out, !Contains("iterations/s"));
  const auto rows = read_csv(dir / "out" / "results.csv");
  const auto table = read_csv(dir / "out" / "table.csv");
  REQUIRE(rows.size() == 4);
  REQUIRE(table.size() == 2);
  std::size_t same = 0;
  for (std::size_t c = 0; c < rows[0].size(); ++c) {
    const std::string key = rows[0][c].substr(0, rows[0][c].find(" ["));
    const std::string unit = rows[0][c].substr(key.size());
    const auto sd = std::find(table[0].begin(), table[0].end(), key + ".sd" + unit);
    if (sd == table[0].end() || rows[1][c].empty() || rows[1][c] != rows[2][c] || rows[2][c] != rows[3][c]) continue;
    INFO(key << " = " << rows[1][c] << " in every run");
    CHECK(number(table[1][static_cast<std::size_t>(sd - table[0].begin())]) == 0.0);
    CHECK(number(table[1][column(table, key + ".mean" + unit)]) == number(rows[1][c]));
    ++same;
  }
  // The bounds, the reference's inputs, the element and bond counts at least.
  CHECK(same >= 10);
  const std::size_t E_lower = column(rows, "E_lower_Pa [Pa]");
  CHECK(rows[1][E_lower] == rows[3][E_lower]);
}

TEST_CASE("results.csv: a guard's warning is a column per stage and quantity holding the doubted value, "
          "the same column in every run that warns",
          "[cli][sweep][slow]") {
  const fs::path dir = scratch_dir("sweep-warnings");
  // A threshold of 1e-12 on the tensile fit's mismatch warns in any run; inf never does.
  write_tiny_study(dir, "vary: {guards.modulus_fit_mismatch: [1.0e-12, .inf]}\n");
  run_ok("sweep sweep.yaml --out out --jobs 2", dir);
  const auto rows = read_csv(dir / "out" / "results.csv");
  REQUIRE(rows.size() == 3);
  for (const std::string& header : rows[0]) CHECK(header.rfind("warnings.0", 0) != 0);
  const std::size_t c = column(rows, "warnings.stages.1.E_M_fit_mismatch [1]");
  std::size_t g = rows[0].size();  // the varied threshold's column, whatever its unit text
  for (std::size_t k = 0; k < rows[0].size(); ++k)
    if (rows[0][k].rfind("guards.modulus_fit_mismatch", 0) == 0) g = k;
  REQUIRE(g < rows[0].size());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    INFO("run " << r << ": threshold " << rows[r][g]);
    if (rows[r][g].find("e-12") != std::string::npos) CHECK(number(rows[r][c]) > 1.0e-12);
    else CHECK(rows[r][c].empty());
  }
}
