// Bad input to the driver: exit code 2 and a message naming the file and the key.
#include "support/cli.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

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
TEST_CASE("thread counts: --threads takes 0 (all the CPUs) to 4096, a negative or larger count, or an exact count "
          "without one, is exit 2 naming the option",
          "[cli]") {
  const auto dir = scratch_dir("cli-threads");
  for (const char* cmd : {"run --threads -1 --out a", "run --threads 5000 --out a", "resume x --out b --threads -2",
                          "replay x --threads -1", "calibrate --threads -1", "run --exact-threads --out a",
                          "run --threads 0 --exact-threads --out a", "resume x --out b --exact-threads",
                          "resume x --out b --threads 0 --exact-threads", "branch x s.csv --out b --threads 0 --exact-threads",
                          "sweep s.yaml --out c --exact-threads --threads-per-run 0"}) {
    INFO(cmd);
    const CliResult r = run_cli(cmd, dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("--threads"));
  }
  // Nothing was run or written for the refused counts.
  CHECK_FALSE(std::filesystem::exists(dir / "a"));
  CHECK_FALSE(std::filesystem::exists(dir / "b"));
  CHECK_FALSE(std::filesystem::exists(dir / "c"));
}

TEST_CASE("an error about an overridden key quotes the override, not a line of the re-emitted scenario", "[cli][scenario]") {
  const auto dir = scratch_dir("cli-set-quotes");
  write_text(dir / "good.yaml", kGood);
  struct Case {
    const char* set;
    const char* says;
  };
  const Case cases[] = {
      {"foo=1", "foo: unknown key"},
      {"sample.build.elements=-5", "sample.build.elements must be an integer >= 8, got -5"},
      {"seed=abc", "seed must be"},
  };
  for (const Case& c : cases) {
    for (const char* scenario : {"good.yaml", ""}) {  // a file, and the bundled default
      const std::string cmd = std::string("run ") + scenario + " --set " + c.set + " --out res";
      INFO(cmd);
      const CliResult r = run_cli(cmd, dir);
      CHECK(r.exit_code == 2);
      std::string quoted = c.set;
      if (quoted.front() == '\'') quoted = quoted.substr(1, quoted.size() - 2);
      CHECK_THAT(r.err, Contains(c.says) && Contains("(from --set '" + quoted + "')"));
      CHECK_THAT(r.err, !Contains("(line "));
    }
  }
  // Without an override the line of the file is given.
  write_text(dir / "bad.yaml", replace(kGood, "elements: 300", "elements: -5"));
  const CliResult r = run_cli("run bad.yaml --out res", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("sample.build.elements") && Contains("(line 3)"));
}

TEST_CASE("cosim: bad input exits 2 naming the option or file, the key and what was expected", "[cli][fmu]") {
  const auto dir = scratch_dir("cli-cosim");
  const std::string fmu = "'" THERMODEM_FMU2 "'";
  write_text(dir / "good.csv", "time [s],T [K]\n0,723.15\n60,713.15\n");
  write_text(dir / "back.csv", "time [s],T [K]\n0,723.15\n60,713.15\n30,703.15\n");
  write_text(dir / "column.csv", "time [s],Tx [K]\n0,723.15\n60,713.15\n");
  struct Case {
    std::string args;
    std::vector<std::string> says;
  };
  const Case cases[] = {
      {fmu + " --schedule good.csv --step -5 --out o", {"--step -5", "> 0"}},
      {fmu + " --schedule good.csv --step 0 --out o", {"--step 0", "> 0"}},
      {fmu + " --schedule good.csv --step 10 --set foo=1 --out o", {"--set foo=1", "no variable 'foo'", "scenario"}},
      {fmu + " --schedule good.csv --step 10 --set sigma_xx=1 --out o", {"--set sigma_xx=1", "output", "parameters"}},
      {"absent.fmu --schedule good.csv --step 10 --out o", {"absent.fmu", "no such FMU file"}},
      {fmu + " --schedule absent.csv --step 10 --out o", {"absent.csv", "cannot read the schedule"}},
      {fmu + " --schedule back.csv --step 10 --out o", {"back.csv:4", "30 s after 60 s", "increase strictly"}},
      {fmu + " --schedule column.csv --step 10 --out o", {"column.csv", "'Tx' is not an input", "its inputs: T"}},
      {fmu + " --schedule good.csv --step 10 --serialize-at soon s.bin --out o", {"--serialize-at soon", "t >= 0"}},
      {fmu + " --schedule good.csv --step 10 --restore-from absent.bin --out o", {"--restore-from absent.bin"}},
  };
  for (const Case& c : cases) {
    INFO("cosim " << c.args);
    const CliResult r = run_cli("cosim " + c.args, dir);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    for (const std::string& s : c.says) CHECK_THAT(r.err, Contains(s));
  }
}

TEST_CASE("cosim: outputs.csv appears only when the run ends well, a failed run leaves its rows in .partial",
          "[cli][fmu]") {
  const auto dir = scratch_dir("cli-cosim-atomic");
  const std::string fmu = "'" THERMODEM_FMU2 "'";
  write_text(dir / "good.csv", "time [s],T [K]\n0,723.15\n30,722.15\n");
  // --restore-at with no state saved before it fails at t = 20 s, after two steps.
  const CliResult bad = run_cli("cosim " + fmu + " --schedule good.csv --step 10 --restore-at 20 --out bad", dir);
  INFO(bad.err);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("--restore-at 20"));
  CHECK_FALSE(fs::exists(dir / "bad" / "outputs.csv"));
  const std::string rows = slurp(dir / "bad" / "outputs.csv.partial");
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 1 + 3);  // header, t = 0, 10, 20 s
  const CliResult good = run_cli("cosim " + fmu + " --schedule good.csv --step 10 --out good", dir);
  INFO(good.err);
  CHECK(good.exit_code == 0);
  CHECK(fs::exists(dir / "good" / "outputs.csv"));
  CHECK_FALSE(fs::exists(dir / "good" / "outputs.csv.partial"));
}

TEST_CASE("inspect reads a packed sample file, tables, records and states, and names what it refuses", "[cli][checkpoint]") {
  const auto dir = scratch_dir("cli-inspect-kinds");
  write_text(dir / "good.yaml", replace(kGood, "iterations: 10}", "iterations: 20}\noutput: {every_iterations: 5}"));
  REQUIRE(run_cli("pack --elements 300 --side 6.0e-4 --solid-fraction 0.5 --out sample.h5", dir).exit_code == 0);
  CliResult r = run_cli("inspect sample.h5", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("sample file:") && Contains("elements:        300 (300 matrix, 0 inclusion)") &&
                        Contains("face sets:"));

  REQUIRE(run_cli("run good.yaml --out res --quiet --checkpoint-every 10", dir).exit_code == 0);
  r = run_cli("inspect res/summary.json", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("run summary:") && Contains("elements:        300") && Contains("warnings:        0"));
  r = run_cli("inspect res/timings.json", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("JSON record:") && Contains("wall_s:"));
  r = run_cli("inspect res/timeseries.h5", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("HDF5 table:") && Contains("/timeseries") && Contains("T [K]"));
  CHECK_THAT(r.out, Contains("rows:            5"));  // iterations 0, 5, 10, 15, 20
  r = run_cli("inspect res/timeseries.csv", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("CSV table:") && Contains("rows:            5") && Contains("T [K]"));
  r = run_cli("inspect res/checkpoints/final.h5", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("checkpoint:") && Contains("iteration:       20"));

  write_text(dir / "notes.txt", "just some words\n");
  r = run_cli("inspect notes.txt", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("notes.txt") && Contains("not a CSV table") && Contains("inspect reads"));
  write_text(dir / "blob.bin", std::string("\x01\x02\x03\x04\x05\x06\x07\x08\x09", 9));
  r = run_cli("inspect blob.bin", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("blob.bin") && Contains("not a file thermodem writes"));
}
