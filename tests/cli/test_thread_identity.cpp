// tools/check_thread_identity.sh on a short variant of scenarios/benchmarks/damaged_vf45_100k.yaml
// (2,000 elements, a few advances): 1 and 2 threads give the same bits, a difference is
// reported with exit 1, bad usage with exit 2. The big runs themselves are not part of ctest.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <sys/stat.h>

using namespace dem::testing;
using Catch::Contains;

namespace {

const std::string kScript = THERMODEM_SOURCE_DIR "/tools/check_thread_identity.sh";
const std::string kScenario = THERMODEM_SOURCE_DIR "/scenarios/benchmarks/damaged_vf45_100k.yaml";
// The 2,000-element bench cube (same element size; above kParallelMinimum, so the element
// loops run on both threads too); 30 s of the schedule: 3 advances of 10 K, 120 iterations.
const std::string kShort =
    " -- --set sample.build.elements=2000 --set sample.build.box_side_m=1.2866e-3"
    " --set 'stages[0].schedule.points=[[0, 723.15], [30, 693.15]]'";

// Runs the script (ARGS shell-quoted) in `cwd` with THERMODEM=`driver`.
CliResult run_script(const std::string& args, const std::filesystem::path& cwd,
                     const std::string& driver = THERMODEM_BINARY) {
  return run_command("THERMODEM='" + driver + "' '" + kScript + "' " + args, cwd, "script");
}

}  // namespace

TEST_CASE("check_thread_identity: 1 and 2 threads break the same bonds on a damaged cooling", "[cli][threads]") {
  const auto dir = scratch_dir("thread-identity");
  const CliResult r = run_script("'" + kScenario + "' runs" + kShort, dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("checkpoints/final.h5: identical") && Contains("timeseries.csv: identical") &&
                        Contains("breaks.csv: identical") && Contains("\nidentical\n"));
  const auto s1 = nlohmann::json::parse(slurp(dir / "runs" / "threads1" / "summary.json"));
  const auto s2 = nlohmann::json::parse(slurp(dir / "runs" / "threads2" / "summary.json"));
  // The thread count is not physics: it is in timings.json, and the summaries are the same bytes.
  CHECK(nlohmann::json::parse(slurp(dir / "runs" / "threads1" / "timings.json"))["threads"] == 1);
  CHECK(nlohmann::json::parse(slurp(dir / "runs" / "threads2" / "timings.json"))["threads"] == 2);
  CHECK(slurp(dir / "runs" / "threads1" / "summary.json") == slurp(dir / "runs" / "threads2" / "summary.json"));
  CHECK(s1["broken_bonds"].get<long>() > 0);  // the short variant breaks bonds too
  CHECK(s1["broken_bonds"] == s2["broken_bonds"]);
  CHECK_THAT(r.out, Contains("1 thread(s): 2000 elements") && Contains("2 thread(s): 2000 elements"));
}

TEST_CASE("check_thread_identity: a difference is named and fails", "[cli][threads]") {
  const auto dir = scratch_dir("thread-identity-diff");
  // A driver that replaces the last row of the 2-thread run's timeseries.csv.
  const auto fake = dir / "fake-thermodem";
  write_text(fake, "#!/bin/sh\nout=\nprev=\nfor a in \"$@\"; do [ \"$prev\" = --out ] && out=$a; prev=$a; done\n"
                   "'" THERMODEM_BINARY "' \"$@\" || exit $?\n"
                   "case \" $* \" in *' --threads 2 '*) sed -i '$ s/.*/1,2,3/' \"$out/timeseries.csv\";; esac\n");
  ::chmod(fake.c_str(), 0755);
  // Only the comparison is under test here: 500 elements, one advance.
  const std::string shorter = " -- --set sample.build.elements=500 --set sample.build.box_side_m=0.8105e-3"
                              " --set 'stages[0].schedule.points=[[0, 723.15], [10, 713.15]]'";
  const CliResult r = run_script("'" + kScenario + "' runs" + shorter, dir, fake.string());
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Contains("checkpoints/final.h5: identical") && Contains("timeseries.csv: DIFFERENT") &&
                        Contains("2 threads: 1,2,3") && Contains("NOT identical"));
}

TEST_CASE("check_thread_identity: bad usage exits 2 with a message", "[cli][threads]") {
  const auto dir = scratch_dir("thread-identity-usage");
  CliResult r = run_script("", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("Usage: tools/check_thread_identity.sh SCENARIO"));
  r = run_script("no-such.yaml", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("no scenario file 'no-such.yaml'"));
  r = run_script("'" + kScenario + "' out extra", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("unexpected argument 'extra'"));
  r = run_script("'" + kScenario + "'", dir, "/no/such/thermodem");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("no driver at '/no/such/thermodem'"));
}
