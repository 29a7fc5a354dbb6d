// thermodem run --checkpoint-every / resume / inspect / replay / branch on a tiny sample
// cooled by 20 K through a schedule stage: restarts continue bit for bit (also across thread
// counts), replay verifies a recorded run and names an altered record, inspect refuses bad
// files with exit code 2.
#include "support/cli.hpp"

#include "checkpoints/checkpoint.hpp"
#include "checkpoints/checkpoint_testing.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <vector>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const char* kTiny = R"(name: tiny
seed: 3
sample:
  build: {elements: 400, box_side_m: 0.752e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.15e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 2.0e8}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900, sigma_f_mu_Pa: 1.0e9}
integrator: {local_damping: 0.3}
stages:
  - schedule: {points: [[0, 293.15], [100, 273.15]], master_step_s: 10, relaxation: every_step,
               relax_max_iterations: 200}
  - relax: {iterations: 50}
output: {every_iterations: 50}
)";

// The physics of a checkpoint as bytes: /meta and the thread count are not physics.
// Compared with same_state (a bool, so a failure does not print the bytes).
std::vector<std::byte> physics(const fs::path& file, bool with_scenario_text = true) {
  dem::Checkpoint c = dem::read_checkpoint(file);
  c.meta = {};
  c.engine.settings.threads = 0;
  if (!with_scenario_text) c.scenario_text.clear();
  return dem::serialize_checkpoint(c);
}
bool same_state(const fs::path& a, const fs::path& b, bool with_scenario_text = true) {
  return physics(a, with_scenario_text) == physics(b, with_scenario_text);
}

fs::path tiny_run(const std::string& name, const std::string& args = "--threads 1") {
  const fs::path dir = scratch_dir(name);
  write_text(dir / "tiny.yaml", kTiny);
  const CliResult r = run_cli("run tiny.yaml --out a --checkpoint-every 500 --keep 10 " + args, dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  return dir;
}

}  // namespace

TEST_CASE("run with checkpoints then resume from a middle checkpoint ends with the same bits", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("resume");
  const fs::path ck = dir / "a" / "checkpoints";
  for (const char* f : {"0.h5", "720.h5", "1200.h5", "1680.h5", "2160.h5", "final.h5"}) CHECK(fs::exists(ck / f));
  CHECK_THAT(slurp(dir / "a" / "history.csv").substr(0, 200),
             Contains("master time [s]") && Contains("T [K]") && Contains("sigma_xx [Pa]") && Contains("eps_zz [1]"));

  CliResult r = run_cli("resume a/checkpoints/1200.h5 --out b --threads 1 --checkpoint-every 500 --keep 10", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::system(("h5diff --exclude-path /meta '" + (ck / "final.h5").string() + "' '" +
                     (dir / "b" / "checkpoints" / "final.h5").string() + "' >/dev/null").c_str()) == 0);
  CHECK(same_state(ck / "final.h5", dir / "b" / "checkpoints" / "final.h5"));
  CHECK(same_state(ck / "2160.h5", dir / "b" / "checkpoints" / "2160.h5"));
  CHECK(slurp(dir / "a" / "history.csv") == slurp(dir / "b" / "history.csv"));
  CHECK(slurp(dir / "a" / "breaks.csv") == slurp(dir / "b" / "breaks.csv"));

  // Two threads on the resumed half: the same physics (only /engine/threads differs).
  r = run_cli("resume a/checkpoints/720.h5 --out c --threads 2", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(same_state(ck / "final.h5", dir / "c" / "checkpoints" / "final.h5"));
}

TEST_CASE("a run on two threads gives the same final checkpoint as on one", "[cli][checkpoint]") {
  const fs::path one = tiny_run("threads-1", "--threads 1");
  const fs::path two = tiny_run("threads-2", "--threads 2");
  CHECK(same_state(one / "a" / "checkpoints" / "final.h5", two / "a" / "checkpoints" / "final.h5"));
}

TEST_CASE("keep K leaves the newest K numbered checkpoints", "[cli][checkpoint]") {
  const fs::path dir = scratch_dir("keep");
  write_text(dir / "tiny.yaml", kTiny);
  const CliResult r = run_cli("run tiny.yaml --out a --checkpoint-every 500 --keep 2 --threads 1", dir);
  REQUIRE(r.exit_code == 0);
  const fs::path ck = dir / "a" / "checkpoints";
  CHECK(fs::exists(ck / "1680.h5"));
  CHECK(fs::exists(ck / "2160.h5"));
  CHECK_FALSE(fs::exists(ck / "1200.h5"));
  CHECK_FALSE(fs::exists(ck / "0.h5"));
  CHECK(fs::exists(ck / "final.h5"));
}

TEST_CASE("replay passes on an untouched run and names an altered history record", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("replay");
  CliResult r = run_cli("replay a", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("10 records") && Contains("bit for bit"));

  const fs::path fin = dir / "a" / "checkpoints" / "final.h5";
  dem::Checkpoint c = dem::read_checkpoint(fin);
  REQUIRE(c.stepper.history.size() == 10);
  double& v = c.stepper.history[6].outputs.sigma_Pa[1];
  v = std::nextafter(v, 0.0);  // one ulp
  dem::write_checkpoint(c, fin);
  r = run_cli("replay a", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Contains("record 6") && Contains("sigma_yy_Pa"));

  r = run_cli("replay nowhere", dir);
  CHECK(r.exit_code == 2);
}

TEST_CASE("branch continues a checkpoint under a CSV schedule and the branch replays", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("branch");
  write_text(dir / "cycle.csv", "time [s],T [K]\n0,273.15\n20,283.15\n40,273.15\n");
  CliResult r = run_cli("branch a/checkpoints/final.h5 cycle.csv --out br --checkpoint-every 400 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const dem::Checkpoint b = dem::read_checkpoint(dir / "br" / "checkpoints" / "final.h5");
  CHECK(b.stepper.history.size() == 14);  // 10 of the run, 4 of the branch: one chain
  CHECK(b.stepper.history.back().input_T_K == 273.15);
  CHECK(b.stepper.history[11].input_T_K == 283.15);
  r = run_cli("replay br", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // The branch's checkpoints resume like a run's.
  r = run_cli("resume br/checkpoints/final.h5 --out br2", dir);
  CHECK(r.exit_code == 0);

  write_text(dir / "bad.csv", "time [s],T [K]\n0,273.15\n10,x\n");
  r = run_cli("branch a/checkpoints/final.h5 bad.csv --out br3", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("bad.csv") && Contains("line 3"));
  write_text(dir / "units.csv", "time,T\n0,273.15\n10,280\n");
  r = run_cli("branch a/checkpoints/final.h5 units.csv --out br3", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("units.csv") && Contains("line 1") && Contains("time [s]"));
  write_text(dir / "sched.yaml", "schedule: {points: [[0, 273.15], [10, 283.15], [5, 280]]}\n");
  r = run_cli("branch a/checkpoints/final.h5 sched.yaml --out br3", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("sched.yaml") && Contains("schedule.points[2]") && Contains("increase strictly"));
}

TEST_CASE("checkpoint-at writes a kept checkpoint at given master times to branch from", "[cli][checkpoint]") {
  const fs::path dir = scratch_dir("checkpoint-at");
  write_text(dir / "tiny.yaml", kTiny);
  CliResult r = run_cli("run tiny.yaml --out a --threads 1 --checkpoint-at 45,70 --keep 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const fs::path ck = dir / "a" / "checkpoints";
  // Master steps of 10 s: the first boundaries at or after 45 s and 70 s.
  REQUIRE(fs::exists(ck / "t50.h5"));
  REQUIRE(fs::exists(ck / "t70.h5"));
  const dem::Checkpoint c = dem::read_checkpoint(ck / "t50.h5");
  CHECK(c.stepper.master_time_s == 50.0);
  CHECK(c.stepper.history.size() == 5);
  CHECK(c.stepper.history.back().input_T_K == Approx(293.15 - 10.0).epsilon(1e-12));
  // Resuming from it ends with the run's final state, and it does not write t50 again.
  r = run_cli("resume a/checkpoints/t50.h5 --out b --threads 1 --checkpoint-at 45,70", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(same_state(ck / "final.h5", dir / "b" / "checkpoints" / "final.h5"));
  CHECK_FALSE(fs::exists(dir / "b" / "checkpoints" / "t50.h5"));
  CHECK(fs::exists(dir / "b" / "checkpoints" / "t70.h5"));
  r = run_cli("run tiny.yaml --out c --checkpoint-at=-1", dir);
  CHECK(r.exit_code != 0);
}

TEST_CASE("a scenario schedule may come from a CSV file next to the scenario", "[cli][checkpoint]") {
  const fs::path dir = scratch_dir("schedule-file");
  std::string text = kTiny;
  const std::string inline_points = "points: [[0, 293.15], [100, 273.15]]";
  text.replace(text.find(inline_points), inline_points.size(), "file: cooling.csv");
  write_text(dir / "tiny.yaml", text);
  write_text(dir / "cooling.csv", "time [s],T [K]\n0,293.15\n100,273.15\n");
  CliResult r = run_cli("run tiny.yaml --out a --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const fs::path ref = tiny_run("schedule-inline");
  CHECK(same_state(dir / "a" / "checkpoints" / "final.h5", ref / "a" / "checkpoints" / "final.h5", false));
  write_text(dir / "cooling.csv", "time [s],T [K]\n0,293.15\n0,273.15\n");
  r = run_cli("run tiny.yaml --out b", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("cooling.csv") && Contains("line 3") && Contains("increase strictly"));
}

TEST_CASE("inspect summarises a checkpoint and refuses bad files with exit code 2", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("inspect");
  const fs::path good = dir / "a" / "checkpoints" / "final.h5";
  CliResult r = run_cli("inspect a/checkpoints/final.h5", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("elements:        400") && Contains("iteration:       2400") &&
                        Contains("history:         10 records") && Contains("scenario:        tiny") &&
                        Contains("format version:  2") && Contains("temperature:") && Contains("broken:"));

  const std::string bytes = slurp(good);
  auto refused = [&](const std::string& file, const std::string& what) {
    const CliResult x = run_cli("inspect " + file, dir);
    INFO(file << ": " << x.out << x.err);
    CHECK(x.exit_code == 2);
    CHECK_THAT(x.err, Contains(file) && Contains(what));
  };
  refused("missing.h5", "not found");
  write_text(dir / "text.h5", "name: not a checkpoint\n");
  refused("text.h5", "not an HDF5 file");
  write_text(dir / "truncated.h5", bytes.substr(0, bytes.size() / 2));
  refused("truncated.h5", "truncated");
  // One flipped byte inside the raw data of /elements/position_x.
  const dem::Checkpoint c = dem::read_checkpoint(good);
  const auto& x = c.engine.elements.position.x;
  const std::string image(reinterpret_cast<const char*>(x.data()), x.size() * sizeof(double));
  const auto at = bytes.find(image);
  REQUIRE(at != std::string::npos);
  std::string damaged = bytes;
  damaged[at + image.size() / 2 + 3] ^= 0x10;
  write_text(dir / "corrupted.h5", damaged);
  refused("corrupted.h5", "checksum");
  dem::detail::CheckpointDefects d;
  d.format_version = dem::kCheckpointFormatVersion + 1;
  dem::detail::write_checkpoint_for_test(c, dir / "version.h5", d);
  refused("version.h5", "version 3");
}
