// `thermodem calibrate` (paper section 5.3: R_mu for nu_M, E_mu for E_M, sigma_f_mu for
// sigma_M_f) on one 300-element sample: the written material, checked again by `--check`,
// meets each target within the search's own tolerance; a target the packing cannot reach is a
// failure with the reason, and no material file. Under `--failure-rule softening` a search of
// sigma_f_mu alone (`--elastic-from`) meets its target under that rule, the file records the
// rule, and the softening rule's strength lies above the paper's at the same sigma_f_mu (and
// equals it as G_f -> 0). Bad values of the rule's options are exit 2 naming the option.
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
TableRow mean_row(const std::string& out, unsigned long size = 300) {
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
        elements == size)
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

TEST_CASE("calibrate: a bad failure rule or fracture energy is exit 2 naming the option, before any test",
          "[cli][calibrate]") {
  const auto dir = scratch_dir("calibrate-rule-options");
  const std::string materials = std::string(THERMODEM_SOURCE_DIR) + "/scenarios/materials/";
  write_text(dir / "bad_rule.yaml", "material: {name: g, E_mu_Pa: 7.6e11, R_mu: 0.27, alpha_mu_per_K: 1.16e-5,\n"
                                    "  density_kg_per_m3: 2570, sigma_f_mu_Pa: 3.4e7}\n"
                                    "calibration: {failure_rule: soft}\n");
  struct Case {
    std::string args;
    std::vector<std::string> says;
  };
  const std::vector<Case> cases{
      {"--failure-rule bogus", {"--failure-rule", "bogus"}},
      {"--failure-rule nonlocal", {"--failure-rule nonlocal", "paper or softening"}},
      {"--failure-rule softening", {"--failure-rule softening", "--fracture-energy"}},
      {"--failure-rule softening --fracture-energy 0", {"--fracture-energy"}},
      {"--failure-rule softening --fracture-energy -7.8", {"--fracture-energy"}},
      {"--elastic-from missing.yaml", {"--elastic-from", "missing.yaml"}},
      {"--elastic-from " + materials + "glass.yaml --start-R-mu 0.2", {"--elastic-from", "--start-R-mu"}},
      {"--elastic-from " + materials + "glass.yaml --check " + materials + "glass.yaml", {"--elastic-from", "--check"}},
      // glass_33k.yaml has no fracture energy: the softening rule needs one given.
      {"--elastic-from " + materials + "glass_33k.yaml --failure-rule softening", {"--fracture-energy", "glass_33k.yaml"}},
      {"--check " + materials + "glass_33k.yaml --failure-rule softening", {"--fracture-energy", "glass_33k.yaml"}},
      {"--check bad_rule.yaml", {"bad_rule.yaml", "calibration.failure_rule", "soft"}},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const CliResult r = run_cli("calibrate " + kSearch + " " + c.args + " --out m.yaml", dir);
    INFO(r.out << r.err);
    CHECK(r.exit_code == 2);
    for (const std::string& s : c.says) CHECK_THAT(r.err, Contains(s));
    CHECK(r.out.find("elements") == std::string::npos);  // no table started
    CHECK_FALSE(std::filesystem::exists(dir / "m.yaml"));
  }
}

TEST_CASE("calibrate: sigma_f_mu alone under the softening rule meets its target, and the file records the rule",
          "[cli][calibrate][slow]") {
  const auto dir = scratch_dir("calibrate-softening");
  const std::string glass = std::string(THERMODEM_SOURCE_DIR) + "/scenarios/materials/glass.yaml";
  const std::string target = " --sigma-f 5.0e7";
  const CliResult r =
      run_cli("calibrate " + kSearch + target + " --elastic-from " + glass + " --failure-rule softening --out s.yaml", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("rule=softening"));  // the search's steps ran under the rule
  CHECK(r.out.find("\nR_mu ") == std::string::npos);  // and no elastic search (its steps start "R_mu ")
  const dem::Material from = dem::read_material_file(glass);
  const dem::Material m = dem::read_material_file(dir / "s.yaml");
  // The elastic set and the values not calibrated are the file's (written with 9 digits, as
  // glass.yaml's have at most), the rule and its G_f recorded.
  CHECK(m.name == from.name);
  CHECK(m.E_mu_Pa == from.E_mu_Pa);
  CHECK(m.R_mu == from.R_mu);
  CHECK(m.nu_mu == from.nu_mu);
  CHECK(m.alpha_mu_per_K == from.alpha_mu_per_K);
  CHECK(m.conductivity_W_per_m_K == from.conductivity_W_per_m_K);
  CHECK(m.fracture_energy_J_per_m2 == from.fracture_energy_J_per_m2);
  CHECK(dem::read_calibrated_failure_rule(dir / "s.yaml") == dem::FailureRule::softening);
  CHECK(dem::read_calibrated_failure_rule(glass) == dem::FailureRule::paper);  // a record that names none

  // --check tests under the file's rule: the search's 1 % tolerance, and the file's 9 digits of
  // sigma_f_mu (hundredths of a percent of the peak, as above).
  const CliResult soft = run_cli("calibrate --check s.yaml " + kSearch + target, dir);
  INFO(soft.out << soft.err);
  REQUIRE(soft.exit_code == 0);
  CHECK_THAT(soft.out, Contains("failure rule softening"));
  const TableRow s_row = mean_row(soft.out);
  REQUIRE(s_row.found);
  CHECK(std::fabs(s_row.sigma_MPa / 50.0 - 1.0) <= 0.015);

  // The same sigma_f_mu under the paper's rule: the bonds the criterion selects break at once
  // instead of carrying load on through the softening branch, so the peak is lower. Beyond
  // the table's printed 0.001 MPa.
  const CliResult paper = run_cli("calibrate --check s.yaml --failure-rule paper " + kSearch + target, dir);
  INFO(paper.out << paper.err);
  REQUIRE(paper.exit_code == 0);
  const TableRow p_row = mean_row(paper.out);
  REQUIRE(p_row.found);
  CHECK(p_row.sigma_MPa < s_row.sigma_MPa - 0.01);
  // The frozen test breaks nothing: E_M and nu_M do not depend on the rule.
  CHECK(p_row.E_GPa == s_row.E_GPa);
  CHECK(p_row.nu == s_row.nu);

  // G_f -> 0: every bond the criterion selects has delta_f <= kappa_0 and breaks at once, as
  // under the paper's rule (docs/softening.md), so the table is the paper's to the printed digit.
  const CliResult brittle = run_cli("calibrate --check s.yaml --fracture-energy 1e-9 " + kSearch + target, dir);
  INFO(brittle.out << brittle.err);
  REQUIRE(brittle.exit_code == 0);
  const TableRow b_row = mean_row(brittle.out);
  REQUIRE(b_row.found);
  CHECK(b_row.sigma_MPa == p_row.sigma_MPa);
}
