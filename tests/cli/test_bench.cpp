// `thermodem bench --json`: the agreed keys on two small cubes, thread determinism
// across processes and runs, the cached samples, and the interleaved --scaling figures.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sstream>
#include <vector>

using namespace dem::testing;
namespace fs = std::filesystem;

namespace {

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) v.push_back(nlohmann::json::parse(line));
  return v;
}

}  // namespace

TEST_CASE("bench --json prints the agreed keys, the same state on 1 and 2 threads, and --scaling ratios",
          "[cli][bench][slow]") {
  const fs::path dir = scratch_dir("bench");
  const std::string args =
      "bench --elements 800 400 --threads 1 2 --iterations 20 --repeats 2 --no-checkpoint --json --scaling 2 "
      "--samples samples";
  const CliResult first = run_cli(args, dir);
  INFO(first.err);
  REQUIRE(first.exit_code == 0);
  const std::vector<nlohmann::json> a = json_lines(first.out);
  REQUIRE(a.size() == 6);  // 2 sizes x 2 thread counts, then one scaling object per thread count
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& j = a[k];
    CHECK(j["elements"].get<int>() == (k < 2 ? 800 : 400));  // in the order given
    CHECK(j["threads"].get<int>() == 1 + k % 2);
    CHECK(j["iterations"].get<int>() == 40);
    CHECK(j["bonds"].get<double>() > 5.0 * j["elements"].get<double>());  // coordination > 10
    for (const char* key : {"bond_updates_per_s", "element_iterations_per_s", "peak_rss_bytes"})
      CHECK(j[key].get<double>() > 0);
    CHECK(j["bond_updates_per_s"].get<double>() ==
          Approx(j["element_iterations_per_s"].get<double>() * j["bonds"].get<double>() /
                 j["elements"].get<double>()));
    CHECK(j["sample_loaded"].get<bool>() == false);
  }
  CHECK(a[0]["state_hash"] == a[1]["state_hash"]);  // bit-identical on 1 and 2 threads
  CHECK(a[2]["state_hash"] == a[3]["state_hash"]);
  CHECK(a[0]["state_hash"] != a[2]["state_hash"]);
  for (int k = 4; k < 6; ++k) {
    const nlohmann::json& s = a[k];
    CHECK(s["threads"].get<int>() == k - 3);
    CHECK(s["scaling_rounds"].get<int>() == 2);
    REQUIRE(s["elements"].size() == 2);
    CHECK(s["elements"][0].get<int>() == 400);  // sorted: ratios are to the smallest
    CHECK(s["elements"][1].get<int>() == 800);
    CHECK(s["cost_ratio_to_smallest"][0].get<double>() == 1.0);
    const double r = s["cost_ratio_to_smallest"][1].get<double>();
    CHECK(r > 0);
    CHECK(s["cost_ratio_min"][1].get<double>() <= r);
    CHECK(s["cost_ratio_max"][1].get<double>() >= r);
    CHECK(s["cost_spread"].get<double>() >= 1.0);
    CHECK(s["ns_per_element_iteration"][1].get<double>() > 0);
    // The parts of the iteration: all timed (the bench glass breaks, so the failure check runs),
    // and together no more than the whole (medians over rounds, so not exactly its sum).
    for (int m = 0; m < 2; ++m) {
      double parts = 0;
      for (const char* part : {"predict", "forces", "failure_check", "correct"}) {
        INFO(part);
        const double v = s["phase_ns_per_element_iteration"][part][m].get<double>();
        CHECK(v > 0);
        parts += v;
      }
      CHECK(parts <= 1.2 * s["ns_per_element_iteration"][m].get<double>());
      CHECK(s["phase_ns_per_element_iteration"]["forces"][m].get<double>() >
            s["phase_ns_per_element_iteration"]["failure_check"][m].get<double>());
    }
  }
  CHECK(fs::exists(dir / "samples" / "bench_400.h5"));
  CHECK(fs::exists(dir / "samples" / "bench_800.h5"));

  // A second run loads the cached samples and ends in the same states.
  const CliResult second =
      run_cli("bench --elements 400 --threads 1 --iterations 20 --repeats 2 --no-checkpoint --json --samples samples",
              dir);
  REQUIRE(second.exit_code == 0);
  const std::vector<nlohmann::json> b = json_lines(second.out);
  REQUIRE(b.size() == 1);
  CHECK(b[0]["sample_loaded"].get<bool>());
  CHECK(b[0]["state_hash"] == a[2]["state_hash"]);
  fs::remove_all(dir);
}

TEST_CASE("bench with THERMODEM_ISA runs the narrower loops and ends in the same state", "[cli][bench][slow]") {
  // The whole iteration (bond loop, gather, predict, correct) in its SSE2 copies against the
  // default (the widest the CPU has): the same state hash, on one and two threads.
  const fs::path dir = scratch_dir("bench_isa");
  const std::string args = "bench --elements 1500 --threads 1 2 --iterations 30 --repeats 1 --no-checkpoint --json";
  const CliResult wide = run_cli(args, dir);
  const CliResult narrow = run_command("THERMODEM_ISA=x86-64 '" THERMODEM_BINARY "' " + args, dir, "isa");
  INFO(wide.err << narrow.err);
  REQUIRE(wide.exit_code == 0);
  REQUIRE(narrow.exit_code == 0);
  const std::vector<nlohmann::json> a = json_lines(wide.out), b = json_lines(narrow.out);
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  CHECK(b[0]["bond_loop_isa"] == "x86-64 (SSE2)");
  for (int k = 0; k < 2; ++k) CHECK(a[k]["state_hash"] == b[k]["state_hash"]);
  const CliResult bad = run_command("THERMODEM_ISA=avx9 '" THERMODEM_BINARY "' " + args, dir, "isa_bad");
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.err, Catch::Contains("THERMODEM_ISA is 'avx9'") && Catch::Contains("expected x86-64-v4, x86-64-v3, x86-64 or baseline"));
}

// DESIGN §4: a checkpoint's cost does not grow with the length of the history: the
// checkpoint file and the state buffer are as large after 600 advances as after 5.
TEST_CASE("bench --state-cost: the checkpoint and the state buffer do not grow with the advances", "[cli][bench][slow]") {
  const fs::path dir = scratch_dir("bench_state_cost");
  const CliResult r = run_cli("bench --elements 300 --state-cost 600,5 --json", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<nlohmann::json> a = json_lines(r.out);
  REQUIRE(a.size() == 2);
  CHECK(a[0]["advances"] == 5);  // sorted
  CHECK(a[1]["advances"] == 600);
  CHECK(a[0]["checkpoint_bytes"].get<long>() > 10000);
  CHECK(a[1]["checkpoint_bytes"] == a[0]["checkpoint_bytes"]);
  CHECK(a[1]["state_buffer_bytes"] == a[0]["state_buffer_bytes"]);
}
