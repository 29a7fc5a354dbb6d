// The failure-rule guard of `thermodem run` (dem::calibration_warnings): a phase that can break,
// whose material file's sigma_f_mu_Pa was calibrated under another rule than the scenario's
// failure.rule, is a warning line on stderr and an object in summary.json's "warnings", naming
// the file, the key calibration.failure_rule, both rules and the file calibrated under the
// scenario's rule; the matching file, and values set by hand, are silent. A sweep's run names the
// file the sweep was given, not the sweep folder's copy of it. The warning is worked out once per
// run: each material file beside the named one is read once.
#include "support/cli.hpp"
#include "support/file_opens.hpp"
#include "support/sweep.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <map>
#include <string>

using namespace dem::testing;
using Catch::Contains;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kMaterials = THERMODEM_SOURCE_DIR "/scenarios/materials/";

// 300 elements of the glass in `matrix` (a material map's text), relaxed for 20 iterations
// under failure.rule `rule`: the guard is the scenario's, before the first iteration.
std::string scenario(const std::string& matrix, const std::string& rule) {
  return "name: rule\nsample:\n  build: {elements: 300, box_side_m: 6.0e-4}\nmaterials:\n  matrix: " + matrix +
         "\nfailure: {rule: " + rule + "}\nstages:\n  - relax: {iterations: 20}\noutput: {every_iterations: 10}\n";
}

struct Ran {
  json warnings;
  std::string err;
};
Ran run(const fs::path& dir, const std::string& name, const std::string& text) {
  write_text(dir / (name + ".yaml"), text);
  const CliResult r = run_cli("run " + name + ".yaml --out " + name + " --quiet --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  return {json::parse(slurp(dir / name / "summary.json"))["warnings"], r.err};
}

}  // namespace

TEST_CASE("guards: a material calibrated under another failure rule than the scenario's warns, naming file and key",
          "[cli][guards]") {
  const fs::path dir = scratch_dir("rule-warning");
  const std::string glass = kMaterials + "glass.yaml", softening = kMaterials + "glass_softening.yaml";

  // glass.yaml: calibrated under the paper's rule (its record names none), run under softening.
  const Ran paper_file = run(dir, "paper_file", scenario("{file: " + glass + "}", "softening"));
  REQUIRE(paper_file.warnings.size() == 1);
  const json& w = paper_file.warnings[0];
  CHECK(w["quantity"] == "materials.matrix.calibration.failure_rule");
  CHECK(w["stage"] == 0);
  CHECK(w["iteration"] == 0);
  CHECK(w["value"] == 0);      // FailureRule::paper, the file's
  CHECK(w["threshold"] == 1);  // FailureRule::softening, the scenario's
  const std::string m = w["message"];
  CHECK_THAT(m, Contains("materials.matrix: " + glass) && Contains("calibration.failure_rule") &&
                    Contains("under failure rule 'paper'") && Contains("failure.rule is 'softening'") &&
                    Contains("thermodem calibrate --elastic-from " + glass + " --failure-rule softening"));
  // The counterpart beside it: same material and search_elements (10,000), calibrated under
  // softening; glass_softening_33k.yaml (33,000) is not it.
  CHECK_THAT(m, Contains("(" + softening + ")"));
  CHECK_THAT(m, !Contains("glass_softening_33k.yaml"));
  CHECK_THAT(paper_file.err, Contains("thermodem: warning: stage 0 (relax), iteration 0: " + m));

  // The matching file is silent; so is glass.yaml under its own rule, and a sigma_f_mu_Pa the
  // scenario sets (a value by hand: no calibration to miss).
  CHECK(run(dir, "matching", scenario("{file: " + softening + "}", "softening")).warnings.empty());
  CHECK(run(dir, "own_rule", scenario("{file: " + glass + "}", "paper")).warnings.empty());
  CHECK(run(dir, "by_hand", scenario("{file: " + glass + ", sigma_f_mu_Pa: 31.06e6}", "softening")).warnings.empty());
  // A phase that cannot break has no strength to miss.
  CHECK(run(dir, "unbreakable", scenario("{file: " + glass + ", sigma_f_mu_Pa: inf}", "softening")).warnings.empty());

  // The other way: glass_softening.yaml under the paper's rule names glass.yaml.
  const Ran softening_file = run(dir, "softening_file", scenario("{file: " + softening + "}", "paper"));
  REQUIRE(softening_file.warnings.size() == 1);
  const std::string back = softening_file.warnings[0]["message"];
  CHECK_THAT(back, Contains(softening) && Contains("under failure rule 'softening'") &&
                       Contains("failure.rule is 'paper'") && Contains("(" + glass + ")"));
  fs::remove_all(dir);
}

TEST_CASE("guards: a sweep's run names the material file the sweep was given, with its counterparts there",
          "[cli][guards][sweep]") {
  const fs::path dir = scratch_dir("rule-warning-sweep");
  std::string base = kTinyScenario;
  const std::string glass = "{file: ../materials/glass.yaml}";
  REQUIRE(base.find(glass) != std::string::npos);
  base.replace(base.find(glass), glass.size(), "{file: ../materials/glass_softening.yaml}");
  write_tiny_study(dir, "vary: {seed: [1]}\n", base);  // under the paper's rule
  fs::copy_file(kMaterials + "glass_softening.yaml", dir / "materials" / "glass_softening.yaml");
  run_ok("sweep sweep.yaml --out out --jobs 1", dir);

  const json w = json::parse(slurp(dir / "out" / "runs" / "seed=1" / "summary.json"))["warnings"];
  REQUIRE(w.size() == 1);
  const std::string m = w[0]["message"];
  const fs::path materials = fs::weakly_canonical(dir / "materials");
  const std::string given = (materials / "glass_softening.yaml").string();
  CHECK_THAT(m, Contains("materials.matrix: " + given + " (copied to ") && Contains("/out/inputs/glass_softening-"));
  CHECK_THAT(m, Contains("(" + (materials / "glass.yaml").string() + ")"));  // its counterpart, beside it
  CHECK_THAT(m, Contains("--elastic-from " + given + " "));
  fs::remove_all(dir);
}

TEST_CASE("guards: a run works out the failure-rule warning once, reading each material file beside once",
          "[cli][guards]") {
  const fs::path dir = scratch_dir("rule-warning-once");
  fs::create_directories(dir / "materials");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(kMaterials))
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / "materials" / e.path().filename()), ++files;
  write_text(dir / "once.yaml", scenario("{file: materials/glass_softening.yaml}", "paper"));
  Ran ran;
  const std::map<std::string, int> opened =
      opens_during(dir / "materials", [&] { ran = run(dir, "once", slurp(dir / "once.yaml")); });
  REQUIRE(ran.warnings.size() == 1);
  CHECK_THAT(ran.warnings[0]["message"].get<std::string>(), Contains("materials/glass.yaml)"));
  CHECK(opened.size() == files);
  for (const auto& [name, count] : opened) {
    INFO(name);
    if (name != "glass_softening.yaml") CHECK(count == 1);  // the warning's search, once (the named file: the reader's too)
  }
  fs::remove_all(dir);
}
