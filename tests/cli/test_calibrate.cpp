// `thermodem calibrate` (paper section 5.3: R_mu for nu_M, E_mu for E_M, sigma_f_mu for
// sigma_M_f) on one 300-element sample: the written material, checked again by `--check`,
// meets each target within the search's own tolerance; a target the packing cannot reach is a
// failure with the reason, and no material file.
#include "support/cli.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

using Catch::Matchers::Contains;
using namespace dem::testing;

namespace {

const std::string kSearch = "--search-elements 300 --seeds 1 --table-elements 300 --threads 1";

// The mean row of the printed convergence table: E_M [GPa], nu_M, sigma_M_f [MPa].
struct TableRow {
  double E_GPa = 0, nu = 0, sigma_MPa = 0;
  bool found = false;
};
TableRow mean_row(const std::string& out) {
  TableRow row;
  std::istringstream lines(out);
  std::string line;
  bool in_means = false;
  while (std::getline(lines, line)) {
    if (line.find("(sd; mean - target)") != std::string::npos) {
      in_means = true;
      continue;
    }
    unsigned long elements = 0;
    if (in_means && std::sscanf(line.c_str(), "%lu %lf %lf %lf", &elements, &row.E_GPa, &row.nu, &row.sigma_MPa) == 4 &&
        elements == 300)
      row.found = true;
  }
  return row;
}

}  // namespace

TEST_CASE("calibrate: the written material meets E_M, nu_M and sigma_M_f within the search's tolerances",
          "[cli][calibrate][slow]") {
  const auto dir = scratch_dir("calibrate");
  const std::string targets = " --E 7.0e10 --nu 0.22 --sigma-f 4.5e7";
  const CliResult r = run_cli("calibrate " + kSearch + targets + " --out m.yaml", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const dem::Material m = dem::read_material_file(dir / "m.yaml");
  CHECK(m.name == "glass");
  CHECK(m.R_mu > 0.1);  // nu_M falls as the beams thicken: 0.22 is below the start's 0.2305

  const CliResult c = run_cli("calibrate --check m.yaml " + kSearch + targets, dir);
  INFO(c.out << c.err);
  REQUIRE(c.exit_code == 0);
  const TableRow row = mean_row(c.out);
  REQUIRE(row.found);
  // E_M is linear in E_mu (in iterations the test does not depend on it: calibration.cpp), so
  // one scaling lands on the target; the table prints 3 decimals of GPa.
  CHECK(std::fabs(row.E_GPa - 70.0) <= 0.0005);
  CHECK(std::fabs(row.nu - 0.22) <= 0.002 + 0.00005);  // nu_tolerance, and the printed 4 decimals
  // The search stops within 1 %; the file's 9 significant digits move a destructive test's peak
  // by hundredths of a percent.
  CHECK(std::fabs(row.sigma_MPa / 45.0 - 1.0) <= 0.015);
}

TEST_CASE("calibrate: a nu_M the packing cannot reach fails with the reason and writes no material",
          "[cli][calibrate][slow]") {
  const auto dir = scratch_dir("calibrate-unreachable");
  // This packing's nu_M stays below 0.233 however thin the beams (0.2321 at R_mu = 0.0027).
  const CliResult r = run_cli("calibrate " + kSearch + " --nu 0.25 --out m.yaml", dir);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("nu_M") && Contains("target 0.25") && Contains("no material written"));
  CHECK(!std::filesystem::exists(dir / "m.yaml"));
}
