// Stages solved statically (`solver: static`, libdem/static) on the tiny two-phase sample: the
// explicit run's E_M and alpha_M at a slow rate, a resume to the same bits, the same bits on
// two threads.
#include "support/cli.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <utility>

using namespace dem::testing;
namespace fs = std::filesystem;

namespace {

// 400 elements, 30 % inclusions, nothing breaks; cooled by 40 K, then a frozen tensile test,
// then an explicit relaxation; `solver` is each elastic stage's.
std::string scenario(const std::string& solver) {
  return R"(name: tiny_static
seed: 3
sample:
  build: {elements: 400, box_side_m: 0.752e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.15e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900}
integrator: {local_damping: 0.3}
temperature: {initial_K: 333.15}
stages:
  - dilatometry: {delta_T_K: -40, dT_per_iteration_K: 0.01, relax_iterations: 2000, solver: )" +
         solver + R"(,
                  fits: [{key: alpha_hot_per_K, from_K: 333.15, to_K: 313.15}]}
  - tensile: {displacement_per_iteration_m: 1.0e-11, max_strain: 1.0e-4, frozen: true, solver: )" +
         solver + R"(}
  - relax: {iterations: 120}
output: {every_iterations: 50}
)";
}

nlohmann::json run(const fs::path& dir, const std::string& solver, const std::string& args) {
  write_text(dir / (solver + ".yaml"), scenario(solver));
  const CliResult r = run_cli("run " + solver + ".yaml " + args, dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  return nlohmann::json::parse(slurp(dir / (solver == "static" ? "s" : "e") / "summary.json"));
}


// The tiny sample with a breakable glass, cooled statically by delta_T_K: the static prefix's
// first-break prediction (timings.json; absent when nothing breaks in the stage) and the
// broken bonds at the end.
std::pair<std::optional<double>, long> breaking_cooling(const fs::path& dir, double delta_T_K) {
  std::string text = scenario("static");
  const std::string glass = "density_kg_per_m3: 2570}";
  text.replace(text.find(glass), glass.size(), "density_kg_per_m3: 2570, sigma_f_mu_Pa: 10.0e6}");
  text = text.substr(0, text.find("  - tensile:")) + "output: {every_iterations: 50}\n";
  write_text(dir / "breaking.yaml", text);
  const std::string out = "b" + std::to_string(static_cast<int>(-delta_T_K));
  const CliResult r = run_cli("run breaking.yaml --threads 1 --out " + out + " --set stages[0].dilatometry.delta_T_K=" +
                                  std::to_string(delta_T_K), dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json t = nlohmann::json::parse(slurp(dir / out / "timings.json"));
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / out / "summary.json"));
  std::optional<double> first;
  if (t["stages"][0].contains("first_break_T_K_static")) first = t["stages"][0]["first_break_T_K_static"].get<double>();
  return {first, s["broken_bonds"].get<long>()};
}
}  // namespace

TEST_CASE("static stages give the slow explicit run's E_M and alpha_M within 0.5 %", "[cli][static]") {
  const fs::path dir = scratch_dir("static_vs_explicit");
  const nlohmann::json s = run(dir, "static", "--out s --threads 1");
  const nlohmann::json e = run(dir, "explicit", "--out e --threads 1");
  // The explicit run's rate bias at 0.01 K and 1e-11 m per iteration is well below 0.5 %
  // (docs/paper/data: halving the rate moves alpha_M by about 0.06 % and E_M by 0.2 %).
  CHECK(s["E_M_Pa"].get<double>() == Approx(e["E_M_Pa"].get<double>()).epsilon(0.005));
  CHECK(s["alpha_M_per_K"]["mean"].get<double>() == Approx(e["alpha_M_per_K"]["mean"].get<double>()).epsilon(0.005));
  CHECK(s["alpha_hot_per_K"]["mean"].get<double>() == Approx(e["alpha_hot_per_K"]["mean"].get<double>()).epsilon(0.005));
  CHECK(s["stages"][0]["solver"] == "static");
  CHECK(s["stages"][0]["residual_force_ratio"].get<double>() < 1e-8);
}

TEST_CASE("a run whose elastic stages were static resumes to the same bits, on two threads too", "[cli][static]") {
  const fs::path dir = scratch_dir("static_resume");
  run(dir, "static", "--out s --threads 1 --checkpoint-every 50 --keep 10");
  // Static stages keep the iteration count: the last stage's start is 0.h5, then 50.h5, 100.h5.
  for (const char* from : {"0.h5", "50.h5"}) {
    INFO(from);
    const CliResult r = run_cli(std::string("resume s/checkpoints/") + from + " --out r --force --threads 2", dir);
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* f : {"summary.json", "timeseries.csv", "breaks.csv"}) {
      INFO(f);
      CHECK(slurp(dir / "s" / f) == slurp(dir / "r" / f));
    }
  }
  const CliResult two = run_cli("run static.yaml --out t --threads 2", dir);
  REQUIRE(two.exit_code == 0);
  CHECK(slurp(dir / "s" / "summary.json") == slurp(dir / "t" / "summary.json"));
  CHECK(slurp(dir / "s" / "timeseries.csv") == slurp(dir / "t" / "timeseries.csv"));
}

TEST_CASE("the static prefix's first break is the sample's, whatever the stage's length", "[cli][static]") {
  const fs::path dir = scratch_dir("static_prefix");
  // The first break's temperature is a property of the sample and the cooling's start: a
  // stage twice as long finds it again, to the search's stop rule (1e-3 of a 0.01 K increment
  // each); a stage ending before it breaks nothing and predicts nothing.
  const auto [first40, broken40] = breaking_cooling(dir, -40);
  const auto [first80, broken80] = breaking_cooling(dir, -80);
  REQUIRE(first40);
  REQUIRE(first80);
  CHECK(*first40 < 333.15);
  CHECK(*first40 > 333.15 - 40);
  CHECK(std::fabs(*first40 - *first80) < 2e-5);
  CHECK(broken40 > 0);
  CHECK(broken80 > broken40);
  const double margin = 333.15 - *first40;
  const auto [first_short, broken_short] = breaking_cooling(dir, -0.5 * margin);
  CHECK_FALSE(first_short);
  CHECK(broken_short == 0);
}
