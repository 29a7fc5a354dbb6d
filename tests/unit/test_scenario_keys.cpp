// The scenario key table (scenario_keys.hpp): docs/scenarios.md is its current markdown, and the
// reader reads through it (every key of the table, used in two scenarios, parses; a key the
// table lacks is refused with the table's list).
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/scenario_keys.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every key of every section of the table at least once, except the exclusive alternatives
// (sample.load, schedule.points vs file: the second scenario) and the other files' sections.
const std::string kEveryKey = R"(name: every_key
seed: 7
threads: 2
sample:
  build: {elements: 200, box_side_m: 6.0e-4, radius_range: 0.2, solid_fraction: 0.6, seed: 3,
          face_tolerance: 0.3, boundary: walls}
  inclusions: {volume_fraction: 0.2, mean_radius_m: 1.0e-4, radius_spread: 0.1, seed: 4, centred_single: false}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, nu_mu: 0.25, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: inf, conductivity_W_per_m_K: 1.0, specific_heat_J_per_kg_K: 840}
  inclusion: {file: materials/alumina.yaml, sigma_f_mu_Pa: 1.0e9}
  interface_bonds: series
integrator: {scheme: tchamwa_wielgosz, phi: 1.1, safety_factor_k: 7, time_step_s: 1.0e-9, local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -10
      dT_per_iteration_K: 0.05
      relax_iterations: 10
      fits: [{key: alpha_M_per_K, from_K: 723.15, to_K: 713.15}]
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-5, hold_iterations: 5, frozen: true,
              failure_drop: 0.3, stop_at_failure: false}
  - relax: {iterations: 10}
  - schedule: {points: [[0, 713.15], [100, 703.15]], master_step_s: 10, max_dT_per_iteration_K: 0.1,
               relaxation: every_step, relax_sigma_tolerance_Pa: 100, relax_eps_tolerance: 1.0e-8,
               relax_max_iterations: 50}
output: {every_iterations: 10, snapshots_every_iterations: 100}
failure: {rule: nonlocal, nonlocal_radius_m: 2.5e-4}
stepper:
  thermal: {time_step_s: 1.0e-3, scheme: explicit, iterations_per_step: 20, broken_conductance_fraction: 0.1,
            initial_T_K: 700, faces: [x_minus, z_plus]}
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
)";

const std::string kAlternatives = R"(name: alternatives
sample:
  load: default.yaml
  inclusions: {centred_single: true}
materials:
  matrix: {file: materials/glass.yaml}
  inclusion: {file: materials/alumina.yaml}
stages:
  - schedule: {file: cycle_branch.csv}
)";

}  // namespace

TEST_CASE("scenario keys: docs/scenarios.md is the key table's current markdown (thermodem keys)", "[scenario]") {
  const fs::path doc = fs::path(THERMODEM_SOURCE_DIR) / "docs" / "scenarios.md";
  INFO("regenerate it: build/bin/thermodem keys > docs/scenarios.md");
  REQUIRE(fs::is_regular_file(doc));
  CHECK(slurp(doc) == dem::scenario_keys_markdown());
}

TEST_CASE("scenario keys: every key of the table has its row in docs/scenarios.md, under its section", "[scenario]") {
  const std::string doc = slurp(fs::path(THERMODEM_SOURCE_DIR) / "docs" / "scenarios.md");
  std::set<std::pair<std::string, std::string>> seen;
  for (const dem::ScenarioKey& k : dem::scenario_keys()) {
    INFO(k.section << " . " << k.key);
    CHECK(seen.insert({k.section, k.key}).second);  // no key twice in a section
    const std::string heading = k.section.empty() ? "\n## top level\n" : "\n## `" + k.section + "`\n";
    const auto at = doc.find(heading);
    REQUIRE(at != std::string::npos);
    const auto next = doc.find("\n## ", at + 1);
    CHECK(doc.substr(at, next == std::string::npos ? std::string::npos : next - at).find("| `" + k.key + "` |") !=
          std::string::npos);
    CHECK(!k.meaning.empty());
    if (k.kind == dem::KeyKind::number) CHECK(!k.unit.empty());
  }
}

TEST_CASE("scenario keys: the reader reads every key of the table through it", "[scenario]") {
  const fs::path dir = fs::path(THERMODEM_SOURCE_DIR) / "scenarios";
  // A mismatch between the table and the reader (a type, a required key) is a std::logic_error.
  dem::Scenario s;
  REQUIRE_NOTHROW(s = dem::parse_scenario(kEveryKey, "every_key.yaml", dir));
  CHECK(s.threads == 2);
  CHECK(s.sample.build->boundary == dem::PackingBoundary::walls);
  CHECK(s.integrator.scheme == dem::Scheme::tchamwa_wielgosz);
  CHECK(s.integrator.safety_factor_k == 7);
  CHECK(s.interface_bonds == dem::InterfaceBonds::series);
  CHECK(s.matrix.conductivity_W_per_m_K == 1.0);
  CHECK(s.matrix.specific_heat_J_per_kg_K == 840);
  CHECK(s.inclusion->conductivity_W_per_m_K == 30);  // from materials/alumina.yaml
  CHECK(std::get<dem::ScheduleStage>(s.stages[3]).stepper.relaxation == dem::Relaxation::every_step);
  CHECK(s.output.snapshots_every_iterations == 100);
  CHECK(s.failure_rule == dem::FailureRule::nonlocal);
  CHECK(s.nonlocal_radius_m == 2.5e-4);
  CHECK(s.stepper_thermal.on);
  CHECK(s.stepper_thermal.time_step_s == 1.0e-3);
  CHECK(s.stepper_thermal.scheme == 0);
  CHECK(s.stepper_thermal.iterations_per_step == 20);
  CHECK(s.stepper_thermal.broken_conductance_fraction == 0.1);
  CHECK(s.stepper_thermal.initial_T_K == 700);
  CHECK(s.stepper_thermal.faces == ((1u << 0) | (1u << 5)));
  REQUIRE_NOTHROW(s = dem::parse_scenario(kAlternatives, "alternatives.yaml", dir));
  CHECK(s.sample.load == dir / "default.yaml");
  CHECK(std::get<dem::ScheduleStage>(s.stages[0]).points.size() >= 2);
  // Every bundled scenario and material file (the sweep files name a scenario: not scenarios).
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    INFO(e.path());
    if (e.path().parent_path().filename() == "materials") {
      CHECK_NOTHROW(dem::read_material_file(e.path()));
    } else if (("\n" + slurp(e.path())).find("\nscenario:") == std::string::npos) {  // not a sweep file
      CHECK_NOTHROW(dem::read_scenario(e.path()));
    }
  }
}

TEST_CASE("scenario keys: a section's unknown key is refused with the table's keys of that section", "[scenario]") {
  const fs::path dir = fs::path(THERMODEM_SOURCE_DIR) / "scenarios";
  std::string allowed;
  for (const std::string& k : dem::scenario_section_keys("stages[].schedule")) allowed += (allowed.empty() ? "" : ", ") + k;
  std::string text = kEveryKey;
  text.replace(text.find("master_step_s: 10"), 17, "master_step: 10");
  CHECK_THROWS_WITH(dem::parse_scenario(text, "x.yaml", dir),
                    Contains("stages[3].schedule.master_step: unknown key") && Contains(allowed));
  CHECK_THROWS_AS(dem::scenario_key("sample.build", "no_such_key"), std::logic_error);
}

TEST_CASE("scenario keys: a bad stepper.thermal is refused naming the key and what was expected", "[scenario]") {
  const fs::path dir = fs::path(THERMODEM_SOURCE_DIR) / "scenarios";
  const std::string head = "name: t\nsample: {build: {elements: 50, box_side_m: 3.0e-4}}\n"
                           "materials: {matrix: {file: materials/glass.yaml}}\nstages: [{relax: {iterations: 1}}]\n";
  CHECK_THROWS_WITH(dem::parse_scenario(head + "stepper: {thermal: {time_step_s: 0}}\n", "t.yaml", dir),
                    Contains("t.yaml") && Contains("stepper.thermal.time_step_s") && Contains("> 0"));
  CHECK_THROWS_WITH(dem::parse_scenario(head + "stepper: {thermal: {iterations_per_step: 5}}\n", "t.yaml", dir),
                    Contains("stepper.thermal.time_step_s"));
  CHECK_THROWS_WITH(dem::parse_scenario(head + "stepper: {thermal: {time_step_s: 1.0e-3, faces: [top]}}\n", "t.yaml", dir),
                    Contains("stepper.thermal.faces[0]") && Contains("x_minus"));
  CHECK_THROWS_WITH(dem::parse_scenario(head + "stepper: {thermal: {time_step_s: 1.0e-3, h: 5}}\n", "t.yaml", dir),
                    Contains("stepper.thermal") && Contains("h"));
  const dem::Scenario uniform = dem::parse_scenario(head, "t.yaml", dir);
  CHECK_FALSE(uniform.stepper_thermal.on);
}
