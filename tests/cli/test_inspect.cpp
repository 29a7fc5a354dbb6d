// `thermodem inspect` on what the other front ends and the run's viewers read: an FMU state
// (cosim --serialize-at, the bytes fmusim --final-fmu-state-file writes), whole, cut short and
// damaged; a run's ParaView snapshot and collection; and summary.json and a checkpoint with
// their numbers to 6 significant digits and units, the bounds and the first break.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <regex>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

// A cooling of 300 elements with breakable glass, 20 % alumina and the Table 1 reference (the
// bounds), then a frozen tensile test; snapshots every 200 iterations.
const char* kCooling = R"(name: inspected
seed: 1
sample:
  build: {elements: 300, box_side_m: 0.7e-3}
  inclusions: {volume_fraction: 0.2, mean_radius_m: 0.15e-3, radius_spread: 0.10}
materials:
  matrix: {name: glass, E_mu_Pa: 7.60123451e11, R_mu: 0.268088, nu_mu: 0.3, alpha_mu_per_K: 11.6e-6,
           density_kg_per_m3: 2570, sigma_f_mu_Pa: 34.3628872e6}
  inclusion: {name: alumina, E_mu_Pa: 2.70917356e13, R_mu: 0.1, nu_mu: 0.3, alpha_mu_per_K: 7.6e-6,
              density_kg_per_m3: 3970, sigma_f_mu_Pa: inf}
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
integrator: {local_damping: 0.3}
temperature: {initial_K: 723.15}
stages:
  - dilatometry: {delta_T_K: -430, dT_per_iteration_K: 0.5, relax_iterations: 300}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 2.0e-5, frozen: true}
output: {every_iterations: 100, snapshots_every_iterations: 200}
)";

std::string six(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// No number printed with more than 6 significant digits (the 17 of a round trip).
void check_no_long_numbers(const std::string& out) {
  const std::regex long_number("[0-9]\\.[0-9]{7,}");
  CHECK_FALSE(std::regex_search(out, long_number));
}

}  // namespace

TEST_CASE("inspect reads an FMU state, and says when one is cut short or damaged (exit 2)", "[cli][fmu]") {
  const fs::path dir = scratch_dir("inspect-fmu-state");
  write_text(dir / "cooling.csv", "time [s],T [K]\n0,723.15\n60,713.15\n");
  const CliResult cosim = run_cli("cosim '" THERMODEM_FMU2 "' --schedule cooling.csv --step 30 --set scenario=" +
                                      std::string(THERMODEM_SOURCE_DIR) + "/tests/fmi/data/small.yaml"
                                      " --set max_dT_per_iteration=0.5 --serialize-at 30 state.bin --out o",
                                  dir);
  INFO(cosim.out << cosim.err);
  REQUIRE(cosim.exit_code == 0);
  CliResult r = run_cli("inspect state.bin", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // 30 s into the cooling by 10 K per 60 s: the input 718.15 K, reached by the ramp (0.5 K steps).
  CHECK_THAT(r.out, Contains("FMU state:       state.bin") && Contains("lifecycle:       StepMode") &&
                        Contains("max_dT_per_iteration 0.5 K") && Contains("inputs:          T 718.15 K (445 °C)") &&
                        Contains("scenario:        fmi_small") && Contains("elements:        300") &&
                        Contains("temperature:     718.15 K (445 °C)") && Contains("master time 30 s"));
  CHECK_THAT(r.out, !Contains("CSV table"));
  check_no_long_numbers(r.out);

  const std::string bytes = slurp(dir / "state.bin");
  write_text(dir / "cut.bin", bytes.substr(0, bytes.size() / 2));
  r = run_cli("inspect cut.bin", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("cut.bin") && Contains("FMU state") && Contains("truncated"));
  write_text(dir / "short.bin", bytes.substr(0, bytes.size() - 3));  // the checksum cut
  r = run_cli("inspect short.bin", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("short.bin") && Contains("truncated"));
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  write_text(dir / "flipped.bin", flipped);
  r = run_cli("inspect flipped.bin", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("flipped.bin") && Contains("damaged FMU state: checksum mismatch"));
}

TEST_CASE("inspect reads a run's ParaView snapshots and collections, a summary and a checkpoint as a person reads "
          "them",
          "[cli]") {
  const fs::path dir = scratch_dir("inspect-run");
  write_text(dir / "s.yaml", kCooling);
  const CliResult run = run_cli("run s.yaml --out a --threads 1 --quiet", dir);
  INFO(run.out << run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  REQUIRE(s["broken_bonds"].get<int>() > 0);  // a cooling by 430 K cracks this glass

  // The summary: the bounds beside the results, the first break, 6 digits and units.
  CliResult r = run_cli("inspect a/summary.json", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("E_M:             " + six(s["E_M_Pa"].get<double>() * 1e-9) + " GPa, Hashin-Shtrikman bounds " +
                             six(s["E_lower_Pa"].get<double>() * 1e-9) + " to " +
                             six(s["E_upper_Pa"].get<double>() * 1e-9) + " GPa"));
  CHECK_THAT(r.out, Contains("alpha_M:         " + six(s["alpha_M_per_K"]["mean"].get<double>()) +
                             " 1/K (mean), Levin bounds " + six(s["alpha_lower_per_K"].get<double>()) + " to " +
                             six(s["alpha_upper_per_K"].get<double>()) + " 1/K"));
  const double first = s["stages"][0]["first_break_T_K"].get<double>();
  CHECK_THAT(r.out, Contains("first break:     at T = " + six(first) + " K (" + six(first - 273.15) +
                             " °C), stage 1 (dilatometry)"));
  CHECK_THAT(r.out, Contains("stages:          2: dilatometry, tensile") && Contains("time step:       " +
                                                                                   six(s["time_step_s"].get<double>()) + " s"));
  check_no_long_numbers(r.out);
  r = run_cli("inspect a/checkpoints/final.h5", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("temperature:     293.15 K (20 °C)") && Contains("first break:     at T = " + six(first)));
  check_no_long_numbers(r.out);

  // A snapshot: its element and bond counts, its field data, its arrays.
  std::vector<fs::path> vtus;
  for (const auto& e : fs::directory_iterator(dir / "a" / "snapshots"))
    if (e.path().extension() == ".vtu") vtus.push_back(e.path());
  std::sort(vtus.begin(), vtus.end());
  REQUIRE(vtus.size() >= 3);
  const std::string last = "a/snapshots/" + vtus.back().filename().string();
  r = run_cli("inspect " + last, dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("ParaView snapshot: " + last) && Contains("elements:        300 (points)") &&
                        Contains("bonds:           " + std::to_string(s["bonds"].get<int>()) + " (cells), " +
                                 std::to_string(s["broken_bonds"].get<int>()) + " broken") &&
                        Contains("iteration:       " + std::to_string(s["iterations"].get<int>())) &&
                        Contains("temperature:     293.15 K") && Contains("point fields:    radius, phase") &&
                        Contains("cell fields:     broken, type, axial_force_N, break_T_K"));
  const std::string vtu = slurp(vtus.back());
  write_text(dir / "cut.vtu", vtu.substr(0, vtu.size() / 2));
  r = run_cli("inspect cut.vtu", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("cut.vtu") && Contains("truncated"));

  // The collections: every snapshot listed once by iteration.
  r = run_cli("inspect a/snapshots/snapshots_by_iteration.pvd", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("ParaView collection: a/snapshots/snapshots_by_iteration.pvd") &&
                        Contains("snapshots:       " + std::to_string(vtus.size()) + ", every file present") &&
                        Contains("time values:     0 to " + std::to_string(s["iterations"].get<int>())));
  r = run_cli("inspect a/snapshots/snapshots.pvd", dir);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("ParaView collection:") && Contains("every file present"));
}
