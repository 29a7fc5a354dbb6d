// Helpers for the `thermodem sweep` tests: a tiny two-phase study, CSV reading, and the
// comparison of two sweeps' tables.
#pragma once

#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dem::testing {

// A few hundred elements, 20 % alumina in glass (the calibrated material files, named relative
// to the scenario as the validation scenarios name them), cooled by 100 K, then a frozen
// tensile test: about 2,600 iterations, a second or two per run.
inline const char* kTinyScenario = R"(name: tiny
seed: 1
sample:
  build: {elements: 300, box_side_m: 0.7e-3}
  inclusions: {volume_fraction: 0.2, mean_radius_m: 0.15e-3, radius_spread: 0.10}
materials:
  matrix: {file: ../materials/glass.yaml}
  inclusion: {file: ../materials/alumina.yaml, sigma_f_mu_Pa: inf}
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry: {delta_T_K: -100, dT_per_iteration_K: 0.05, relax_iterations: 300,
                  fits: [{key: alpha_M_per_K, from_K: 723.15, to_K: 623.15}]}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 2.0e-5, frozen: true}
output: {every_iterations: 200}
)";

// Writes `dir`/scen/base.yaml (kTinyScenario unless `scenario` is given), the material files
// it names in `dir`/materials/, and `dir`/sweep.yaml with `sweep_body` (set:, vary:).
inline void write_tiny_study(const std::filesystem::path& dir, const std::string& sweep_body,
                             const std::string& scenario = kTinyScenario) {
  std::filesystem::create_directories(dir / "scen");
  std::filesystem::create_directories(dir / "materials");
  for (const char* m : {"glass.yaml", "alumina.yaml"})
    std::filesystem::copy_file(std::filesystem::path(THERMODEM_SOURCE_DIR) / "scenarios" / "materials" / m,
                               dir / "materials" / m, std::filesystem::copy_options::overwrite_existing);
  write_text(dir / "scen" / "base.yaml", scenario);
  write_text(dir / "sweep.yaml", "scenario: scen/base.yaml\n" + sweep_body);
}

// Runs `thermodem ARGS` in `dir` and requires exit code 0 (its output shown when not).
inline CliResult run_ok(const std::string& args, const std::filesystem::path& dir) {
  const CliResult r = run_cli(args, dir);
  INFO("thermodem " << args << "\n" << r.out << r.err);
  REQUIRE(r.exit_code == 0);
  return r;
}

// The 2 x 2 study of the tests: two inclusion fractions, two seeds.
inline const char* kTinyVary =
    "set: {sample.build.elements: 300}\n"
    "vary:\n"
    "  sample.inclusions.volume_fraction: [0.10, 0.20]\n"
    "  seed: [1, 2]\n";

// A CSV file as rows of fields (quoted fields unquoted); row 0 is the header.
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::vector<std::vector<std::string>> rows;
  const std::string text = slurp(file);
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (quoted) {
      if (c == '"' && k + 1 < text.size() && text[k + 1] == '"') field += '"', ++k;
      else if (c == '"') quoted = false;
      else field += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field), field.clear();
    } else if (c == '\n') {
      row.push_back(field), field.clear();
      rows.push_back(row), row.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

// The column of `rows` whose header is `name`; fails the test when there is none.
inline std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  REQUIRE_FALSE(rows.empty());
  for (std::size_t c = 0; c < rows[0].size(); ++c)
    if (rows[0][c] == name) return c;
  FAIL("no column " << name);
  return 0;
}

// results.csv and table.csv of two sweep folders are the same, byte for byte (summary.json is
// deterministic: wall times go to each run's timings.json and the sweep's timings.csv).
inline void check_same_tables(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const char* t : {"results.csv", "table.csv"}) {
    INFO(t << " of " << a << " and " << b);
    CHECK(std::filesystem::exists(a / t));
    CHECK(slurp(a / t) == slurp(b / t));
  }
}

}  // namespace dem::testing
