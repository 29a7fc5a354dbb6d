// What users write by hand or with a spreadsheet: the CSV forms every CSV reader accepts
// (core/csv_text.hpp; here the scenario's schedule reader), and `--set` paths that name
// sections a scenario lacks.
#include "support/csv_forms.hpp"
#include "thermodem/core/csv_text.hpp"
#include "thermodem/scenario/overrides.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("thermodem-test-forms-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("csv: every form a spreadsheet or an editor writes gives the same rows", "[csv]") {
  for (const auto& [form, text] : dem::testing::schedule_csv_forms()) {
    INFO(form);
    const std::vector<dem::CsvRow> rows = dem::csv_rows(text);
    REQUIRE(rows.size() == 3);
    CHECK(rows[0].cells == std::vector<std::string>{"time [s]", "T [K]"});
    CHECK(rows[1].cells == std::vector<std::string>{"0", "723.15"});
    CHECK(rows[2].cells == std::vector<std::string>{"4300", "293.15"});
  }
  // Quotes keep what they hold: commas, '#', spaces, a doubled quote.
  const auto rows = dem::csv_rows("\"a, b\",\" # not a comment \",\"say \"\"hi\"\"\"\n");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].cells == std::vector<std::string>{"a, b", " # not a comment ", "say \"hi\""});
  // Line numbers count every line of the file (for messages), whatever its line ends.
  CHECK(dem::csv_rows("# c\r\n\r\nx,y\r\n")[0].line == 3);
  // An empty cell inside a row is kept (a missing value), trailing ones are not.
  CHECK(dem::csv_rows("1,,3,,\n")[0].cells == std::vector<std::string>{"1", "", "3"});
  CHECK_THAT(refusal([] { dem::csv_rows("x,y\n\"open,1\n"); }), Contains("line 2") && Contains("does not close"));
  CHECK_THAT(refusal([] { dem::csv_rows("\"a\"b,1\n"); }), Contains("line 1") && Contains("after the closing quote"));
}

TEST_CASE("schedule files: each CSV form reads to the same points, comments included", "[csv][scenario]") {
  for (const auto& [form, text] : dem::testing::schedule_csv_forms()) {
    INFO(form);
    const fs::path file = write_temp("form.csv", text);
    const dem::ScheduleStage s = dem::read_schedule_file(file);
    REQUIRE(s.points.size() == 2);
    CHECK(s.points[0].t_s == 0);
    CHECK(s.points[0].T_K == 723.15);
    CHECK(s.points[1].t_s == 4300);
    CHECK(s.points[1].T_K == 293.15);
  }
  // What docs/scenarios.md promises: `#` comments, inline too, in minutes and Celsius.
  const fs::path c = write_temp("c.csv", "# a furnace programme, in minutes\ntime [min],T [C]\n0, 450\n"
                                         "30, 20   # the turning point\n");
  const dem::ScheduleStage s = dem::read_schedule_file(c);
  REQUIRE(s.points.size() == 2);
  CHECK(s.points[1].t_s == 1800);
  CHECK(s.points[1].T_K == Approx(293.15).margin(1e-12));
  // A value that is not a number is still refused, by line and column.
  const fs::path bad = write_temp("bad.csv", "time [s],T [K]\n0,723.15\n10,hot\n");
  CHECK_THAT(refusal([&] { dem::read_schedule_file(bad); }), Contains("line 3") && Contains("T must be a finite number"));
}

TEST_CASE("overrides: --set creates the sections its key path names, and the reader validates them", "[scenario][overrides]") {
  const std::string text = "name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: "
                           "{E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}\nstages:\n"
                           "  - relax: {iterations: 1}\n";
  const auto parse = [&](const std::vector<std::string>& sets) {
    return dem::parse_scenario(dem::apply_overrides(text, sets, "x.yaml"), "x.yaml", ".", sets);
  };
  CHECK(parse({"integrator.local_damping=0.1"}).integrator.local_damping == 0.1);
  CHECK(parse({"guards.kinetic_strain_ratio=0.5", "output.every_iterations=7"}).guards.kinetic_strain_ratio == 0.5);
  CHECK(parse({"sample.inclusions.centred_single=true", "materials.inclusion.E_mu_Pa=2e9",
               "materials.inclusion.R_mu=1", "materials.inclusion.alpha_mu_per_K=0",
               "materials.inclusion.density_kg_per_m3=1000", "sample.inclusions.mean_radius_m=2e-4"})
            .inclusion.has_value());
  // A created section is validated as any: an unknown key or section is refused by name, a
  // value out of range as always.
  CHECK_THAT(refusal([&] { parse({"integrator.local_dampin=0.1"}); }), Contains("local_dampin"));
  CHECK_THAT(refusal([&] { parse({"integratr.local_damping=0.1"}); }), Contains("integratr"));
  CHECK_THAT(refusal([&] { parse({"integrator.local_damping=1"}); }),
             Contains("integrator.local_damping") && Contains("in [0, 1)"));
  // A list index into a list the text lacks is refused as before.
  CHECK_THAT(refusal([&] { dem::apply_overrides("name: x\n", {"stages[0].relax.iterations=3"}, "x.yaml"); }),
             Contains("no list element [0]"));
}

TEST_CASE("scenario defaults give the quasi-static physics: local damping 0.3 as the bundled scenarios", "[scenario]") {
  const dem::Scenario s = dem::parse_scenario(
      "name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: {E_mu_Pa: 1e9, R_mu: 2, "
      "alpha_mu_per_K: 0, density_kg_per_m3: 1000}\nstages:\n  - relax: {iterations: 1}\n",
      "x.yaml", ".");
  CHECK(s.integrator.local_damping == 0.3);
  // The material files' calibration record is the guards' reference for nu_M.
  const dem::Scenario g = dem::parse_scenario(
      "name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: {file: "
      "materials/glass.yaml}\n  inclusion: {file: materials/alumina.yaml, sigma_f_mu_Pa: inf}\nstages:\n"
      "  - relax: {iterations: 1}\n",
      "x.yaml", THERMODEM_SOURCE_DIR "/scenarios");
  REQUIRE(g.calibration[0].nu_M);
  CHECK(*g.calibration[0].nu_M == 0.23);
  REQUIRE(g.calibration[1].nu_M);
  CHECK(*g.calibration[1].nu_M == 0.24);
  // A key that sets nu_M overrides the calibration: no reference then.
  const dem::Scenario o = dem::parse_scenario(
      "name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: {file: "
      "materials/glass.yaml, R_mu: 0.2}\nstages:\n  - relax: {iterations: 1}\n",
      "x.yaml", THERMODEM_SOURCE_DIR "/scenarios");
  CHECK_FALSE(o.calibration[0].nu_M);
}

TEST_CASE("a material file's calibration record gives the rule its sigma_f_mu_Pa is calibrated under", "[scenario]") {
  const auto read = [](const std::string& matrix, const std::string& rule = "paper") {
    return dem::parse_scenario("name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: " +
                                   matrix + "\nfailure: {rule: " + rule + "}\nstages:\n  - relax: {iterations: 1}\n",
                               "x.yaml", THERMODEM_SOURCE_DIR "/scenarios");
  };
  const dem::Scenario paper = read("{file: materials/glass.yaml}");  // a record that names no rule
  CHECK(paper.calibration[0].file == std::filesystem::path(THERMODEM_SOURCE_DIR "/scenarios/materials/glass.yaml"));
  REQUIRE(paper.calibration[0].failure_rule);
  CHECK(*paper.calibration[0].failure_rule == dem::FailureRule::paper);
  CHECK(dem::calibration_warnings(paper).empty());
  const dem::Scenario soft = read("{file: materials/glass_softening.yaml}", "softening");
  REQUIRE(soft.calibration[0].failure_rule);
  CHECK(*soft.calibration[0].failure_rule == dem::FailureRule::softening);
  CHECK(dem::calibration_warnings(soft).empty());
  // Under another rule: one warning, the rules as FailureRule values.
  const std::vector<dem::GuardWarning> w = dem::calibration_warnings(read("{file: materials/glass_softening.yaml}"));
  REQUIRE(w.size() == 1);
  CHECK(w[0].quantity == "materials.matrix.calibration.failure_rule");
  CHECK(w[0].value == static_cast<double>(dem::FailureRule::softening));
  CHECK(w[0].threshold == static_cast<double>(dem::FailureRule::paper));
  // The scenario's own sigma_f_mu_Pa, and a material of keys alone, have no calibrated rule.
  CHECK_FALSE(read("{file: materials/glass_softening.yaml, sigma_f_mu_Pa: 3e7}").calibration[0].failure_rule);
  const dem::Scenario keys = read("{E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000, "
                                  "sigma_f_mu_Pa: 1e6, fracture_energy_J_per_m2: 1}", "softening");
  CHECK(keys.calibration[0].file.empty());
  CHECK_FALSE(keys.calibration[0].failure_rule);
  CHECK(dem::calibration_warnings(keys).empty());
  // A rule the table does not know: refused, naming the material file and the key.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("thermodem-rule-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.yaml") << "material: {E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}\n"
                                   "calibration: {failure_rule: cohesive}\n";
  CHECK_THAT(refusal([&] { read("{file: " + (dir / "m.yaml").string() + "}"); }),
             Contains("m.yaml") && Contains("calibration.failure_rule") && Contains("cohesive"));
  std::filesystem::remove_all(dir);
}
