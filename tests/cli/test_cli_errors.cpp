// Bad input to the driver: exit code 2 and a message naming the file and the key.
#include "support/cli.hpp"

#include <catch2/catch.hpp>

using namespace dem::testing;
using Catch::Contains;

namespace {

const char* kGood = R"(name: tiny
sample:
  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
stages:
  - relax: {iterations: 10}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto k = s.find(from);
  REQUIRE(k != std::string::npos);
  return s.replace(k, from.size(), to);
}

}  // namespace

TEST_CASE("bad scenarios exit with code 2 and name the file and the key", "[cli]") {
  const auto dir = scratch_dir("cli-errors");
  struct Case {
    const char* what;
    std::string text;
    const char* key;
  };
  const Case cases[] = {
      {"unknown key", replace(kGood, "R_mu: 0.1", "R_mu: 0.1, Rmu: 2"), "Rmu"},
      {"wrong type", replace(kGood, "elements: 300", "elements: many"), "sample.build.elements"},
      {"negative size", replace(kGood, "box_side_m: 6.0e-4", "box_side_m: -6.0e-4"), "sample.build.box_side_m"},
      {"missing sample file", replace(kGood, "build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}",
                                      "load: nowhere.h5"), "sample.load"},
  };
  for (const Case& c : cases) {
    SECTION(c.what) {
      write_text(dir / "bad.yaml", c.text);
      const CliResult r = run_cli("run bad.yaml --out res", dir);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, Contains("bad.yaml") && Contains(c.key));
      CHECK_FALSE(std::filesystem::exists(dir / "res" / "summary.json"));
    }
  }
  SECTION("missing scenario file") {
    const CliResult r = run_cli("run absent.yaml", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("absent.yaml") && Contains("not found"));
  }
  SECTION("a time step above the critical one") {
    write_text(dir / "dt.yaml", replace(kGood, "stages:", "integrator: {time_step_s: 1.0e-6}\nstages:"));
    const CliResult r = run_cli("run dt.yaml --out res", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("dt.yaml") && Contains("integrator") && Contains("critical time step"));
  }
  SECTION("a bad override") {
    write_text(dir / "good.yaml", kGood);
    const CliResult r = run_cli("run good.yaml --set sample.build.elements=-5 --out res", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("good.yaml") && Contains("sample.build.elements"));
  }
}

// (A test name must not start with "--" nor hold ';': Catch2 and catch_discover_tests read them.)
TEST_CASE("thread counts: --threads takes 0 (all the CPUs) to 4096, a negative or larger count is exit 2 naming the option",
          "[cli]") {
  const auto dir = scratch_dir("cli-threads");
  for (const char* cmd : {"run --threads -1 --out a", "run --threads 5000 --out a", "resume x --out b --threads -2",
                          "replay x --threads -1", "calibrate --threads -1"}) {
    INFO(cmd);
    const CliResult r = run_cli(cmd, dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("--threads"));
  }
  // Nothing was run or written for the refused counts.
  CHECK_FALSE(std::filesystem::exists(dir / "a"));
  CHECK_FALSE(std::filesystem::exists(dir / "b"));
}
