// thermodem run / resume of a water quench with static mechanics (tools/driver/run.cpp's
// run_thermal): the stage's static solver is always the one of the engine's broken flags, so a
// run resumed mid-stage after breaks sets up the solver the uninterrupted run was using and ends
// with its bits, on one thread and on two.
#include "support/cli.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <string>

using namespace dem::testing;
namespace fs = std::filesystem;

namespace {

// quench_glass.yaml's shock on 500 elements for 12 thermal steps (breaks from the first steps
// on: dT = 200 K is four times the critical dT), then a short relax.
const std::string kQuench = std::string(R"(name: quench_resume
seed: 1
sample:
  build: {elements: 500, box_side_m: 2.2e-3}
materials:
  matrix: {file: )") + THERMODEM_SOURCE_DIR + R"(/scenarios/materials/glass.yaml}
temperature: {initial_K: 493.15}
stages:
  - thermal:
      duration_s: 0.06
      time_step_s: 5.0e-3
      mechanics: static
      iterations_per_step: 20
      faces:
        all: {condition: convection, h_W_per_m2_K: 3.0e4, T_inf_K: 293.15}
  - relax: {iterations: 40}
output: {every_iterations: 20}
)";

std::size_t broken_in(const fs::path& checkpoint) {
  const dem::Checkpoint c = dem::read_checkpoint(checkpoint);
  return static_cast<std::size_t>(std::count(c.engine.bonds.broken.begin(), c.engine.bonds.broken.end(), 1));
}

}  // namespace

TEST_CASE("a static quench resumed mid-stage after breaks ends with the uninterrupted run's bits", "[cli][checkpoint][thermal]") {
  const fs::path dir = scratch_dir("resume-quench");
  write_text(dir / "q.yaml", kQuench);
  CliResult r = run_cli("run q.yaml --out a --checkpoint-every 40 --keep 20 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const fs::path ck = dir / "a" / "checkpoints";
  // Thermal steps end at 20, 40, ... 240 iterations; 120.h5 is after six of the twelve.
  const std::size_t before = broken_in(ck / "120.h5"), after = broken_in(ck / "240.h5");
  INFO("broken bonds at 120 and 240 iterations: " << before << ", " << after);
  REQUIRE(before > 0);     // the resume comes after breaks
  REQUIRE(after > before);  // and bonds break after it too
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s) after the resume");
    r = run_cli("resume a/checkpoints/120.h5 --out b --force --threads " + std::to_string(threads), dir);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(std::system(("h5diff --exclude-path /meta --exclude-path /engine/threads '" + (ck / "final.h5").string() +
                       "' '" + (dir / "b" / "checkpoints" / "final.h5").string() + "' >/dev/null").c_str()) == 0);
    for (const char* f : {"summary.json", "timeseries.csv", "breaks.csv"}) {
      INFO(f);
      CHECK(slurp(dir / "a" / f) == slurp(dir / "b" / f));
    }
  }
}
