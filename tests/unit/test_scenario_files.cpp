// Every YAML file the project ships under scenarios/ and fmi_wrapper/resources/, and the tests'
// own scenarios (tests/*/data/), reads as what it is: a sweep file (a top-level
// `vary:`) through read_sweep, which builds and validates every run's scenario; a material file
// (a top-level `material:`) through read_material_file; any other as a scenario through
// read_scenario. The files are found when the test runs, so a new file is covered without a line
// here; the sweep files' runs are also listed by ctest's `sweep_file.*` (`sweep --dry-run`).
#include "support/cli.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/sweep.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> shipped_yaml_files() {
  std::vector<fs::path> files;
  const fs::path root = THERMODEM_SOURCE_DIR;
  for (const fs::path& dir : {root / "scenarios", root / "fmi_wrapper" / "resources", root / "tests" / "fmi" / "data",
                              root / "tests" / "fuzz" / "data"})
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A 64-element sample file, packed and written once.
const fs::path& small_sample_file() {
  static const fs::path file = [] {
    dem::PackingSpec spec;
    spec.elements = 64;
    spec.box_side_m = 1.0e-3;
    spec.seed = 3;
    const fs::path f = dem::testing::scratch_dir("scenario_files") / "sample.h5";
    dem::write_sample(dem::build_sample(spec), f);
    return f;
  }();
  return file;
}

bool has_top_level_key(const std::string& text, const std::string& key) {
  return std::regex_search(text, std::regex("(^|\n)" + key + ":"));
}

}  // namespace

TEST_CASE("every YAML file shipped in scenarios/ and the FMU resources and the tests data reads and validates as what it is", "[scenario]") {
  const std::vector<fs::path> files = shipped_yaml_files();
  std::size_t scenarios = 0, sweeps = 0, materials = 0;
  for (const fs::path& file : files) {
    INFO(file.string());
    const std::string text = dem::testing::slurp(file);
    if (has_top_level_key(text, "vary")) {
      const dem::Sweep sweep = dem::read_sweep(file);
      CHECK_FALSE(sweep.runs.empty());
      ++sweeps;
    } else if (has_top_level_key(text, "material")) {
      const dem::Material m = dem::read_material_file(file);
      CHECK(m.E_mu_Pa > 0);
      ++materials;
    } else {
      // The FMU's scenario (and the fuzz targets' copy of it) loads `sample.h5` beside it, a file
      // the FMU's build (or the fuzz run) writes: here a small sample packed for the test.
      std::vector<std::string> overrides;
      if (std::regex_search(text, std::regex("\n +load: sample\\.h5")))
        overrides.push_back("sample.load=" + small_sample_file().string());
      const dem::Scenario s = dem::read_scenario(file, overrides);
      CHECK_FALSE(s.name.empty());
      CHECK_FALSE(s.stages.empty());
      ++scenarios;
    }
  }
  // The bundled default and the FMU's scenario are among them; each kind is present.
  const auto named = [&](const fs::path& tail) {
    return std::any_of(files.begin(), files.end(), [&](const fs::path& f) {
      return f.filename() == tail.filename() && f.parent_path().filename() == tail.parent_path().filename();
    });
  };
  CHECK(named("scenarios/default.yaml"));
  CHECK(named("resources/scenario.yaml"));
  CHECK(scenarios >= 2);
  CHECK(sweeps >= 1);
  CHECK(materials >= 1);
}
