// The physics guards in `thermodem run` / `resume` (tools/driver/run.cpp, libdem/probes/guards.hpp):
// a fatal fault stops the run with exit 1, a message naming the stage, iteration, element and
// quantity, and no checkpoint of the bad state; a doubtful result is a warning line and an
// object in summary.json's "warnings".
#include "support/cli.hpp"
#include "support/two_phase_500.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

using namespace dem::testing;
using Catch::Contains;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// 300 elements cooled from 723.15 K with the default scenario's two regression windows.
const char* kCooling = R"(name: guards
sample:
  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry:
      delta_T_K: -430
      dT_per_iteration_K: 0.5
      relax_iterations: 300
      fits:
        - {key: alpha_M_undamaged_per_K, from_K: 723.15, to_K: 573.15}
        - {key: alpha_M_per_K, from_K: 573.15, to_K: 293.15}
output: {every_iterations: 10}
)";

// 300 elements relaxed at T0 (no load), checkpoints every 20 iterations.
const char* kRelax = R"(name: rest
sample:
  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
stages:
  - relax: {iterations: 100}
output: {every_iterations: 10}
)";

json summary(const fs::path& dir) { return json::parse(slurp(dir / "summary.json")); }

const json* warning(const json& s, const std::string& quantity) {
  for (const json& w : s["warnings"])
    if (w["quantity"] == quantity) return &w;
  return nullptr;
}

std::size_t h5_files(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(dir, ec)) n += f.path().extension() == ".h5";
  return n;
}

// A checkpoint of kRelax at iteration 40 with `edit` applied to its engine state, as bad.h5.
template <class Edit>
fs::path edited_checkpoint(const fs::path& dir, Edit edit) {
  write_text(dir / "rest.yaml", kRelax);
  const CliResult r = run_cli("run rest.yaml --out a --quiet --checkpoint-every 20 --keep 10", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(summary(dir / "a")["warnings"].empty());  // the untouched run: none
  dem::Checkpoint c = dem::read_checkpoint(dir / "a" / "checkpoints" / "40.h5");
  edit(c.engine.elements);
  fs::create_directories(dir / "bad");
  dem::write_checkpoint(c, dir / "bad" / "bad.h5");
  return dir / "bad" / "bad.h5";
}

}  // namespace

TEST_CASE("guards: regression windows outside the cooled range warn, in the output and in summary.json", "[cli][guards]") {
  const auto dir = scratch_dir("guards-windows");
  write_text(dir / "cool.yaml", kCooling);
  SECTION("the whole range: no warning") {
    const CliResult r = run_cli("run cool.yaml --out res", dir);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, !Contains("warning"));
    CHECK(summary(dir / "res")["warnings"] == json::array());
  }
  SECTION("delta_T_K = -1 (the issue's case): one window holds no point, the other 1 K of its 150 K") {
    // (relaxed long enough: the sample, bonded at T0 = 293.15 K and started at 723.15 K, first
    // expands freely; 300 iterations leave it moving, which the residual guard rightly reports)
    const CliResult r = run_cli("run cool.yaml --out res --set 'stages[0].dilatometry.delta_T_K=-1' "
                                "--set 'stages[0].dilatometry.relax_iterations=3000'", dir);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, Contains("thermodem: warning: stage 0 (dilatometry)") &&
                          Contains("regression alpha_M_per_K over [293.15, 573.15] K holds 0 points") &&
                          Contains("[722.15, 723.15] K") && Contains("not a measurement"));
    CHECK_THAT(r.err, Contains("regression alpha_M_undamaged_per_K over [573.15, 723.15] K reaches 149 K outside"));
    CHECK_THAT(r.out, Contains("2 warnings"));
    const json s = summary(dir / "res");
    REQUIRE(s["warnings"].size() == 2);
    const json* p = warning(s, "fits.alpha_M_per_K.points");
    REQUIRE(p);
    CHECK((*p)["value"] == 0);
    CHECK((*p)["threshold"] == 2);
    CHECK((*p)["stage"] == 0);
    CHECK((*p)["stage_type"] == "dilatometry");
    CHECK((*p)["iteration"] == s["iterations"]);
    const json* o = warning(s, "fits.alpha_M_undamaged_per_K.outside_K");
    REQUIRE(o);
    CHECK((*o)["value"].get<double>() == Approx(149).margin(1e-9));
    CHECK((*o)["threshold"].get<double>() == 0.5);  // one ramp increment
  }
}

TEST_CASE("guards: a dilatometry that ends unrelaxed warns of its residual force ratio", "[cli][guards]") {
  const auto dir = scratch_dir("guards-residual");
  write_text(dir / "cool.yaml", kCooling);
  // 50 K in 10 increments, no relaxation, no damping: the sample still rings when alpha_M is read.
  const CliResult r = run_cli("run cool.yaml --out res --set 'stages[0].dilatometry.delta_T_K=-50' "
                              "--set 'stages[0].dilatometry.dT_per_iteration_K=5' "
                              "--set 'stages[0].dilatometry.relax_iterations=0' --set integrator.local_damping=0 "
                              "--set 'stages[0].dilatometry.fits=[]'", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json s = summary(dir / "res");
  const double ratio = s["stages"][0]["residual_force_ratio"].get<double>();
  CHECK(ratio > 0.05);
  const json* w = warning(s, "residual_force_ratio");
  REQUIRE(w);
  CHECK((*w)["value"].get<double>() == ratio);
  CHECK((*w)["threshold"].get<double>() == 0.05);
  CHECK_THAT(r.err, Contains("the relaxation ended with residual force ratio") && Contains("0 relax_iterations"));
}

TEST_CASE("guards: a NaN or an escaped element stops the run with exit 1 and writes no checkpoint of it",
          "[cli][guards]") {
  const auto dir = scratch_dir("guards-fatal");
  SECTION("a NaN velocity") {
    const fs::path bad = edited_checkpoint(dir, [](dem::ElementStore& el) {
      el.velocity.x[7] = std::numeric_limits<double>::quiet_NaN();
    });
    // a checkpoint would be due after every iteration: the guard refuses the first
    const CliResult r = run_cli("resume bad/bad.h5 --out res --checkpoint-every 1", dir);
    CHECK(r.exit_code == 1);
    // one iteration spread the NaN to element 7's neighbours (their forces, then velocities): the
    // first element in index order with a non-finite value is named
    CHECK_THAT(r.err, Contains("run failed: stage 0 (relax), iteration 41: element ") && Contains(" x = nan"));
    CHECK_THAT(r.err, Contains("no checkpoint written of it"));
    CHECK(h5_files(dir / "res" / "checkpoints") == 0);
    CHECK_FALSE(fs::exists(dir / "res" / "summary.json"));
    // the edited file and the run it came from are as they were
    CHECK_NOTHROW(dem::read_checkpoint(bad));
    CHECK(h5_files(dir / "a" / "checkpoints") == 6);  // 0, 20, ..., 100 and final
  }
  SECTION("an element thrown out of the sample") {
    const fs::path bad = edited_checkpoint(dir, [](dem::ElementStore& el) { el.velocity.x[7] = 1e6; });  // [m/s]
    const CliResult r = run_cli("resume bad/bad.h5 --out res --checkpoint-every 1", dir);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.err, Contains("run failed: stage 0 (relax), iteration 41: element 7 left the sample") &&
                          Contains("guards.escape_fraction 0.1"));
    CHECK(h5_files(dir / "res" / "checkpoints") == 0);
    CHECK_FALSE(fs::exists(dir / "res" / "summary.json"));
  }
  SECTION("energy put into a sample at rest (every element at 0.2 m/s): a kinetic-energy warning, not a stop") {
    // 0.2 m/s: 2e-10 m per iteration (dt ~ 1e-9 s) only; the bonds hold it; the energy guard warns
    const fs::path bad = edited_checkpoint(dir, [](dem::ElementStore& el) {
      for (std::size_t i = 0; i < el.size(); ++i) el.velocity.x[i] = 0.2;
    });
    const CliResult r = run_cli("resume bad/bad.h5 --out res", dir);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const json s = summary(dir / "res");
    const json* w = warning(s, "kinetic_energy_J");
    REQUIRE(w);
    CHECK((*w)["value"].get<double>() > (*w)["threshold"].get<double>());
    CHECK((*w)["iteration"] == 50);  // the first check after the edit (every 10 iterations)
    CHECK_THAT(r.err, Contains("kinetic energy") && Contains("energy is being created"));
  }
}

TEST_CASE("guards: a damaged cooling too fast to be quasi-static warns of its K / U; a 4 times slower one does not",
          "[cli][guards]") {
  // 500 elements, 30 % alumina in the calibrated glass (tests/cli/test_keys_alone.cpp's sample), cooled
  // 450 -> 20 C as the paper does: at 0.05 K per iteration the cracks' kinetic energy averages
  // 0.0074 of the elastic energy after the first break (above guards.cracking_kinetic_ratio), at
  // 0.0125 K 0.0012 (below).
  const auto dir = scratch_dir("guards-cracking");
  write_text(dir / "crack.yaml", two_phase_500_scenario("crack_guard") +
                                    "  - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.05, relax_iterations: 500}\n");
  const CliResult fast = run_cli("run crack.yaml --out fast --threads 1", dir);
  INFO(fast.err);
  REQUIRE(fast.exit_code == 0);
  const json f = summary(dir / "fast");
  REQUIRE(f["broken_bonds"].get<int>() > 0);
  const double ratio_fast = f["stages"][0]["cracking_kinetic_ratio"]["mean"].get<double>();
  const json* w = warning(f, "cracking_kinetic_ratio");
  REQUIRE(w);
  CHECK((*w)["value"].get<double>() == ratio_fast);
  CHECK(ratio_fast > (*w)["threshold"].get<double>());
  CHECK_THAT((*w)["message"].get<std::string>(), Contains("lower stages[0].dilatometry.dT_per_iteration_K") &&
                                                     Contains("or set stages[0].dilatometry.rate_control"));
  CHECK_THAT(fast.err, Contains("thermodem: warning: stage 0 (dilatometry)") && Contains("guards.cracking_kinetic_ratio"));

  const CliResult slow = run_cli("run crack.yaml --out slow --threads 1 --set 'stages[0].dilatometry.dT_per_iteration_K=0.0125'", dir);
  INFO(slow.err);
  REQUIRE(slow.exit_code == 0);
  const json s = summary(dir / "slow");
  REQUIRE(s["broken_bonds"].get<int>() > 0);
  CHECK_FALSE(warning(s, "cracking_kinetic_ratio"));
  // The kinetic energy of a steady ramp grows as its rate squared, that of cracks released at a
  // rate and damped in a fixed time as the rate: a 4 times slower cooling at least 4 times lower
  // (3: one small sample's noise).
  CHECK(s["stages"][0]["cracking_kinetic_ratio"]["mean"].get<double>() < ratio_fast / 3);
}
