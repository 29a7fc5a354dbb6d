// Bad `sample.notch` keys: exit code 2 and a message naming the file and the key.
#include "support/cli.hpp"

#include <catch2/catch.hpp>

using namespace dem::testing;
using Catch::Contains;

namespace {

std::string scenario_with_notch(const std::string& notch) {
  return "name: notched\n"
         "sample:\n"
         "  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}\n"
         "  notch: " + notch + "\n"
         "materials:\n"
         "  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}\n"
         "stages:\n"
         "  - relax: {iterations: 10}\n";
}

}  // namespace

TEST_CASE("bad notch keys exit with code 2 and name the key", "[cli][notch]") {
  const auto dir = scratch_dir("notch-errors");
  struct Case {
    const char* what;
    const char* notch;
    const char* key;
  };
  const Case cases[] = {
      {"face along the normal", "{normal: x, position_m: 3.0e-4, face: x_minus, depth_m: 1.0e-4}", "sample.notch.face"},
      {"plane outside the box", "{position_m: 7.0e-4, depth_m: 1.0e-4}", "sample.notch.position_m"},
      {"deeper than the sample", "{position_m: 3.0e-4, depth_m: 6.0e-4}", "sample.notch.depth_m"},
      {"negative depth", "{position_m: 3.0e-4, depth_m: -1.0e-4}", "sample.notch.depth_m"},
      {"missing depth", "{position_m: 3.0e-4}", "sample.notch.depth_m"},
      {"unknown normal", "{normal: w, position_m: 3.0e-4, depth_m: 1.0e-4}", "sample.notch.normal"},
      {"unknown key", "{position_m: 3.0e-4, depth_m: 1.0e-4, width_m: 1.0e-4}", "width_m"},
  };
  for (const Case& c : cases) {
    SECTION(c.what) {
      write_text(dir / "bad.yaml", scenario_with_notch(c.notch));
      const CliResult r = run_cli("run bad.yaml --out res", dir);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, Contains("bad.yaml") && Contains(c.key));
    }
  }
  SECTION("a loaded sample's box is checked when the notch is cut") {
    REQUIRE(run_cli("pack --elements 300 --side 6.0e-4 --solid-fraction 0.5 --out sample.h5", dir).exit_code == 0);
    write_text(dir / "loaded.yaml", "name: loaded\nsample:\n  load: sample.h5\n"
                                    "  notch: {position_m: 3.0e-4, depth_m: 9.0e-4}\n"
                                    "materials:\n  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, "
                                    "density_kg_per_m3: 2570}\nstages:\n  - relax: {iterations: 10}\n");
    const CliResult r = run_cli("run loaded.yaml --out res2", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("loaded.yaml") && Contains("sample.notch.depth_m"));
  }
}
