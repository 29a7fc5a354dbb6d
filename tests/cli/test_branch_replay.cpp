// `thermodem branch` as the long-runs example of README.md and docs/runs.md uses it: a branch with no checkpoint
// option replays (its start is a numbered checkpoint), and a schedule starting at t = 0 from a
// checkpoint at another master time says where its times go, in the times history.csv holds.
#include "support/cli.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const char* kCooling = R"(name: cooling
sample:
  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
stages:
  - schedule: {points: [[0, 293.15], [100, 273.15]], master_step_s: 10, relaxation: every_step,
               relax_max_iterations: 100}
output: {every_iterations: 50}
)";

// The `master time [s]` of history.csv's last record.
double last_master_time(const fs::path& history) {
  std::stringstream in(slurp(history));
  std::string line, last, header;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const std::size_t column = static_cast<std::size_t>(std::count(header.begin(), header.begin() + header.find(",master time [s]"), ',')) + 1;
  std::stringstream cells(last);
  std::string cell;
  for (std::size_t k = 0; k <= column; ++k) std::getline(cells, cell, ',');
  return std::stod(cell);
}

}  // namespace

TEST_CASE("a branch without checkpoint options replays, and its shifted schedule says so in history.csv's times",
          "[cli][checkpoint]") {
  const fs::path dir = scratch_dir("branch-replay");
  write_text(dir / "cooling.yaml", kCooling);
  CliResult r = run_cli("run cooling.yaml --out a --threads 1 --checkpoint-at 50", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  write_text(dir / "back.csv", "time [s],T [C]\n0,10\n30,20\n");  // starts at 0, the checkpoint at 50 s
  r = run_cli("branch a/checkpoints/t50.h5 back.csv --out br --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("master time 50 s") && Contains("schedule 0 -> 30 s") &&
                        Contains("its times shifted by +50 s to master time 50 -> 80 s (history.csv)"));
  CHECK(last_master_time(dir / "br" / "history.csv") == Approx(80.0).margin(1e-9));
  r = run_cli("replay br", dir);  // was: exit 2, "no numbered checkpoint (<iteration>.h5) of this run"
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // A schedule in the checkpoint's own times is not shifted, and says nothing of it.
  write_text(dir / "on.csv", "time [s],T [K]\n50,283.15\n70,293.15\n");
  r = run_cli("branch a/checkpoints/t50.h5 on.csv --out br2 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("schedule 50 -> 70 s") && !Contains("shifted"));
  CHECK(last_master_time(dir / "br2" / "history.csv") == Approx(70.0).margin(1e-9));
}
