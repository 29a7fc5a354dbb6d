// The failure-rule warning's search for counterparts (dem::calibration_warnings): every material
// file beside the one a scenario names is read once, the named file too, whatever rule each
// is calibrated under. Counted with inotify: each open of a file in the folder is one event.
#include "support/file_opens.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("the failure-rule warning reads each material file beside the named one once", "[scenario]") {
  const fs::path dir = fs::temp_directory_path() / ("thermodem-counterparts-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(THERMODEM_SOURCE_DIR "/scenarios/materials"))
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / e.path().filename()), ++files;
  REQUIRE(files >= 3);  // glass_softening.yaml, its counterpart glass.yaml, and others to pass over
  const dem::Scenario sc = dem::parse_scenario(
      "name: x\nsample:\n  build: {elements: 8, box_side_m: 1e-3}\nmaterials:\n  matrix: {file: " +
          (dir / "glass_softening.yaml").string() + "}\nfailure: {rule: paper}\nstages:\n  - relax: {iterations: 1}\n",
      "x.yaml", dir);
  std::vector<dem::GuardWarning> w;
  const std::map<std::string, int> opened = dem::testing::opens_during(dir, [&] { w = dem::calibration_warnings(sc); });
  REQUIRE(w.size() == 1);
  CHECK_THAT(w[0].message, Contains("(" + (dir / "glass.yaml").string() + ")"));  // the search found it
  CHECK(opened.size() == files);  // every material file of the folder was looked at ...
  for (const auto& [name, count] : opened) {
    INFO(name);
    CHECK(count == 1);  // ... and read once
  }
  fs::remove_all(dir);
}
