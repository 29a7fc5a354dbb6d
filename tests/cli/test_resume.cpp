// thermodem run --checkpoint-every / resume / inspect / replay / branch on a tiny sample
// cooled by 20 K through a schedule stage, then relaxed: restarts continue bit for bit (also
// across thread counts) and give the uninterrupted run's outputs byte for byte, replay verifies
// a recorded run and names an altered record, inspect refuses bad files with exit code 2.
#include "support/cli.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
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
reference:
  matrix: {E_Pa: 72.0e9, nu: 0.23, alpha_per_K: 11.6e-6}
  inclusion: {E_Pa: 340.0e9, nu: 0.24, alpha_per_K: 7.6e-6}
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

// The outputs a resumed run must give byte for byte.
const char* const kOutputs[] = {"summary.json", "timeseries.csv", "timeseries.h5", "breaks.csv", "history.csv",
                                "history.h5"};

// (history.csv/.h5 only when a schedule stage ran.)
void check_same_outputs(const fs::path& a, const fs::path& b) {
  for (const char* f : kOutputs) {
    INFO(f);
    const bool history = std::string(f).rfind("history", 0) == 0;
    if (!history) REQUIRE(fs::exists(a / f));
    CHECK(fs::exists(a / f) == fs::exists(b / f));
    CHECK(slurp(a / f) == slurp(b / f));
  }
  if (fs::exists(a / "snapshots" / "snapshots.pvd")) {  // the ParaView snapshots: the same list, the same files
    CHECK(slurp(a / "snapshots" / "snapshots.pvd") == slurp(b / "snapshots" / "snapshots.pvd"));
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(a / "snapshots")) {
      INFO(e.path().filename());
      CHECK(slurp(e.path()) == slurp(b / "snapshots" / e.path().filename()));
      n += e.path().extension() == ".vtu";
    }
    for (const auto& e : fs::directory_iterator(b / "snapshots")) n -= e.path().extension() == ".vtu";
    CHECK(n == 0);
  }
  for (const auto& e : fs::recursive_directory_iterator(b)) {  // nothing half-written left behind
    const std::string name = e.path().filename().string();
    CHECK(name.find(".tmp-") == std::string::npos);
    CHECK(name.find(".partial") == std::string::npos);
  }
}

}  // namespace

TEST_CASE("run with checkpoints then resume from a middle checkpoint ends with the same bits", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("resume");
  const fs::path ck = dir / "a" / "checkpoints";
  // 240 iterations per advance; a checkpoint at the stage start, then after every 500; the
  // relax stage starts at 2400.
  for (const char* f : {"0.h5", "720.h5", "1200.h5", "1680.h5", "2160.h5", "2400.h5", "final.h5"})
    CHECK(fs::exists(ck / f));
  CHECK_THAT(slurp(dir / "a" / "history.csv").substr(0, 200),
             Contains("master time [s]") && Contains("T [K]") && Contains("sigma_xx [Pa]") && Contains("eps_zz [1]"));

  CliResult r = run_cli("resume a/checkpoints/1200.h5 --out b --threads 1 --checkpoint-every 500 --keep 10", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::system(("h5diff --exclude-path /meta '" + (ck / "final.h5").string() + "' '" +
                     (dir / "b" / "checkpoints" / "final.h5").string() + "' >/dev/null").c_str()) == 0);
  CHECK(same_state(ck / "final.h5", dir / "b" / "checkpoints" / "final.h5"));
  CHECK(same_state(ck / "2160.h5", dir / "b" / "checkpoints" / "2160.h5"));
  check_same_outputs(dir / "a", dir / "b");

  // Exactly two threads on the resumed half: the same physics (only /engine/threads differs), the same
  // outputs; a resume from the relax stage's start and from the end too.
  for (const char* from : {"720.h5", "2400.h5", "final.h5"}) {
    INFO(from);
    r = run_cli(std::string("resume a/checkpoints/") + from + " --out c --force --threads 2 --exact-threads", dir);
    REQUIRE(r.exit_code == 0);
    CHECK(same_state(ck / "final.h5", dir / "c" / "checkpoints" / "final.h5"));
    check_same_outputs(dir / "a", dir / "c");
  }
}

// The tiny sample cooled by 40 K (with both CTE regressions), relaxed, then a frozen tensile
// test: a checkpoint every 100 iterations in each; ParaView snapshots every 150.
std::string stages_scenario() {
  std::string text = kTiny;
  const std::string sch = "  - schedule: {points: [[0, 293.15], [100, 273.15]], master_step_s: 10, relaxation: every_step,\n"
                          "               relax_max_iterations: 200}\n"
                          "  - relax: {iterations: 50}\n";
  text.replace(text.find(sch), sch.size(),
               "  - dilatometry: {delta_T_K: -40, dT_per_iteration_K: 0.1, relax_iterations: 100,\n"
               "                  fits: [{key: alpha_hot_per_K, from_K: 333.15, to_K: 313.15},\n"
               "                         {key: alpha_M_per_K, from_K: 313.15, to_K: 293.15}]}\n"
               "  - tensile: {displacement_per_iteration_m: 5.0e-11, max_strain: 1.0e-4, frozen: true}\n");
  text.replace(text.find("integrator:"), 0, "temperature: {initial_K: 333.15}\n");
  text.replace(text.find("output: {every_iterations: 50}"), 30,
               "output: {every_iterations: 50, snapshots_every_iterations: 150}");
  return text;
}

TEST_CASE("dilatometry, relaxation and tensile stages resume mid-stage to the same bits on the other thread count",
          "[cli][checkpoint][slow]") {
  const fs::path dir = scratch_dir("stages");
  write_text(dir / "s.yaml", stages_scenario());
  CliResult r = run_cli("run s.yaml --out a --threads 1 --checkpoint-every 100 --keep 100", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  REQUIRE(summary["stages"][0]["iterations"] == 500);  // 400 ramp + 100 relaxation
  const int tensile = summary["stages"][1]["iterations"];
  REQUIRE(tensile > 300);
  const fs::path ck = dir / "a" / "checkpoints";
  // In the ramp, in the relaxation, at the tensile test's start, in the loading.
  for (const std::string& from : std::vector<std::string>{"200", "400", "500", std::to_string(500 + tensile / 200 * 100)}) {
    INFO("from " << from << ".h5");
    REQUIRE(fs::exists(ck / (from + ".h5")));
    r = run_cli("resume a/checkpoints/" + from + ".h5 --out b --force --threads 2", dir);
    REQUIRE(r.exit_code == 0);
    CHECK(std::system(("h5diff --exclude-path /meta --exclude-path /engine/threads '" + (ck / "final.h5").string() +
                       "' '" + (dir / "b" / "checkpoints" / "final.h5").string() + "' >/dev/null").c_str()) == 0);
    check_same_outputs(dir / "a", dir / "b");
  }
  const dem::Checkpoint mid = dem::read_checkpoint(ck / "200.h5");
  CHECK(mid.stage.kind == dem::StageKind::dilatometry);
  CHECK(mid.stage.step == 200);
  CHECK(mid.stage.fits.size() == 2);
  // 333.15 -> 313.15 K: every ramp iteration so far (the 200th ends on the range's bound,
  // within which it falls or not by a rounding of T).
  CHECK(mid.stage.fits[0].n >= 199);
  CHECK(mid.stage.fits[0].n <= 200);
  CHECK(dem::read_checkpoint(ck / "400.h5").stage.step == 400);  // the ramp's last
  r = run_cli("replay a --threads 2", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("time-series rows") && Contains("bit for bit"));
}

TEST_CASE("a resume in place continues the run's own folder to the same outputs", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("in-place");
  REQUIRE(std::system(("cp -r '" + (dir / "a").string() + "' '" + (dir / "ref").string() + "'").c_str()) == 0);
  // As a killed run leaves it: the end's outputs gone, partial files longer than the checkpoint.
  fs::remove(dir / "a" / "summary.json");
  fs::rename(dir / "a" / "timeseries.csv", dir / "a" / "timeseries.csv.partial");
  std::ofstream(dir / "a" / "timeseries.csv.partial", std::ios::app) << "9999,half a row";
  write_text(dir / "a" / "summary.json.tmp-999999999", "{");  // a dead writer's temporary
  CliResult r = run_cli("resume a/checkpoints/1200.h5 --out a --threads 1 --checkpoint-every 500 --keep 10", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("in place"));
  check_same_outputs(dir / "ref", dir / "a");
  CHECK(same_state(dir / "ref" / "checkpoints" / "final.h5", dir / "a" / "checkpoints" / "final.h5"));
  CHECK(same_state(dir / "ref" / "checkpoints" / "2160.h5", dir / "a" / "checkpoints" / "2160.h5"));
  // The folder's run only: another run's checkpoint is not taken for it.
  const fs::path other = tiny_run("in-place-other");
  fs::copy_file(other / "a" / "checkpoints" / "final.h5", dir / "a" / "checkpoints" / "999999.h5");
  r = run_cli("resume a --out a2", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Contains("999999.h5") && Contains("not of this folder's run"));
  CHECK_THAT(r.out, Contains("resuming from a/checkpoints/final.h5"));
  r = run_cli("resume a/checkpoints/999999.h5 --out a", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("not the checkpoint's run"));
}

TEST_CASE("a run into a folder holding another run's files exits 2 untouched; --force runs clean", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("used-folder");
  const auto listing = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir / "a"))
      names.push_back(e.path().string() + " " + std::to_string(e.is_regular_file() ? fs::file_size(e) : 0));
    std::sort(names.begin(), names.end());
    return names;
  };
  const auto before = listing();
  const std::string summary = slurp(dir / "a" / "summary.json");
  CliResult r = run_cli("run tiny.yaml --out a --checkpoint-every 500 --keep 3 --threads 1", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--out a") && Contains("another run's files") && Contains("checkpoints") &&
                        Contains("summary.json") && Contains("--force"));
  CHECK(listing() == before);
  CHECK(slurp(dir / "a" / "summary.json") == summary);
  r = run_cli("resume a/checkpoints/1200.h5 --out a/../a --threads 1", dir);  // its own folder: in place, fine
  CHECK(r.exit_code == 0);
  fs::create_directories(dir / "b");
  write_text(dir / "b" / "notes.txt", "mine\n");  // not a run's file: kept
  fs::create_directories(dir / "b" / "checkpoints");
  write_text(dir / "b" / "checkpoints" / "99999.h5", "an old run's");
  r = run_cli("resume a/checkpoints/1200.h5 --out b --threads 1", dir);
  CHECK(r.exit_code == 2);
  r = run_cli("run tiny.yaml --out b --force --checkpoint-every 500 --keep 3 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(slurp(dir / "b" / "notes.txt") == "mine\n");
  CHECK_FALSE(fs::exists(dir / "b" / "checkpoints" / "99999.h5"));
  // --keep 3 keeps this run's newest: 1680, 2160 and the relax stage's start 2400.
  for (const char* f : {"1680.h5", "2160.h5", "2400.h5", "final.h5"}) CHECK(fs::exists(dir / "b" / "checkpoints" / f));
  CHECK_FALSE(fs::exists(dir / "b" / "checkpoints" / "1200.h5"));
  const std::string id = nlohmann::json::parse(slurp(dir / "b" / "run.json"))["run_id"];
  CHECK(dem::read_checkpoint(dir / "b" / "checkpoints" / "2160.h5").meta.run_id == id);
  CHECK(dem::read_checkpoint(dir / "b" / "checkpoints" / "final.h5").meta.run_id == id);
  check_same_outputs(dir / "a", dir / "b");
  r = run_cli("replay b", dir);
  CHECK(r.exit_code == 0);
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
  CHECK(fs::exists(ck / "2160.h5"));
  CHECK(fs::exists(ck / "2400.h5"));
  CHECK_FALSE(fs::exists(ck / "1680.h5"));
  CHECK_FALSE(fs::exists(ck / "0.h5"));
  CHECK(fs::exists(ck / "final.h5"));
}

namespace {

// history.csv with the sigma_yy of record k moved by one ulp.
void alter_history(const fs::path& file, std::size_t k) {
  std::vector<std::string> lines;
  std::stringstream in(slurp(file));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() > k + 1);
  std::vector<std::string> fields;
  std::stringstream row(lines[k + 1]);
  for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
  REQUIRE(fields.size() > 7);
  std::ostringstream v;
  v << std::setprecision(17) << std::nextafter(std::stod(fields[7]), 0.0);  // column 7: sigma_yy [Pa]
  fields[7] = v.str();
  std::string joined;
  for (std::size_t c = 0; c < fields.size(); ++c) joined += (c ? "," : "") + fields[c];
  lines[k + 1] = joined;
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  write_text(file, text);
}

}  // namespace

TEST_CASE("replay passes on an untouched run and names an altered history record", "[cli][checkpoint][slow]") {
  const fs::path dir = tiny_run("replay");
  CliResult r = run_cli("replay a", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("10 records") && Contains("bit for bit"));
  r = run_cli("replay a --threads 2", dir);
  CHECK(r.exit_code == 0);

  alter_history(dir / "a" / "history.csv", 6);
  r = run_cli("replay a", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Contains("record 6") && Contains("sigma_yy"));

  r = run_cli("replay nowhere", dir);
  CHECK(r.exit_code == 2);
}

TEST_CASE("replay names an altered record before its start checkpoint by the checksum", "[cli][checkpoint]") {
  const fs::path dir = scratch_dir("replay-prefix");
  write_text(dir / "tiny.yaml", kTiny);
  REQUIRE(run_cli("run tiny.yaml --out a --checkpoint-every 500 --keep 2 --threads 1", dir).exit_code == 0);
  alter_history(dir / "a" / "history.csv", 1);  // before the oldest kept checkpoint
  const CliResult r = run_cli("replay a", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Contains("history.csv is not the file the checkpoints recorded"));
}

TEST_CASE("branch continues a checkpoint under a CSV schedule and the branch replays", "[cli][checkpoint]") {
  const fs::path dir = tiny_run("branch");
  write_text(dir / "cycle.csv", "time [s],T [K]\n0,273.15\n20,283.15\n40,273.15\n");
  CliResult r = run_cli("branch a/checkpoints/final.h5 cycle.csv --out br --checkpoint-every 400 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  // It says where it branched from and the range its schedule covers (not first and last).
  CHECK_THAT(r.out, Contains("branched from a/checkpoints/final.h5") && Contains("at the end of the run") &&
                        Contains("iteration 2450") && Contains("T 273.15 .. 283.15 K") &&
                        Contains("range 273.15 .. 283.15 K"));
  CHECK_THAT(r.out, !Contains("resumed") && !Contains("Selsing"));  // no cooling below its start
  CHECK(nlohmann::json::parse(slurp(dir / "a" / "summary.json"))["selsing_cooling_K"].get<double>() ==
        Approx(20.0).margin(1e-9));  // the run's own: 293.15 -> 273.15 K
  const dem::Checkpoint b = dem::read_checkpoint(dir / "br" / "checkpoints" / "final.h5");
  CHECK(b.stepper.history.records == 14);  // 10 of the run, 4 of the branch: one chain
  const std::string history = slurp(dir / "br" / "history.csv");
  CHECK(std::count(history.begin(), history.end(), '\n') == 15);  // header + 14 records
  CHECK(history.substr(0, slurp(dir / "a" / "history.csv").size()) == slurp(dir / "a" / "history.csv"));
  const auto input_T = [&](std::size_t record) {  // column 2: input_T [K]
    std::stringstream in(history);
    std::string line;
    for (std::size_t k = 0; k <= record + 1; ++k) std::getline(in, line);
    const auto a = line.find(',', line.find(',') + 1) + 1;
    return std::stod(line.substr(a, line.find(',', a) - a));
  };
  CHECK(input_T(11) == 283.15);
  CHECK(input_T(13) == 273.15);
  const auto summary = nlohmann::json::parse(slurp(dir / "br" / "summary.json"));
  CHECK_FALSE(summary.contains("selsing_pressure_Pa"));
  CHECK(summary["stages"][0]["T_min_K"] == 273.15);
  CHECK(summary["stages"][0]["T_max_K"].get<double>() == Approx(283.15).margin(1e-9));
  CHECK(summary["volume_fraction"] == nlohmann::json::parse(slurp(dir / "a" / "summary.json"))["volume_fraction"]);
  r = run_cli("replay br", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  // The branch's checkpoints resume like a run's.
  r = run_cli("resume br/checkpoints/final.h5 --out br2", dir);
  CHECK(r.exit_code == 0);
  check_same_outputs(dir / "br", dir / "br2");
  // A branch that cools below its start reports Selsing's pressure for that cooling only.
  write_text(dir / "cool.csv", "time [s],T [K]\n0,273.15\n20,253.15\n");
  r = run_cli("branch a/checkpoints/1200.h5 cool.csv --out br4 --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("stage 0 (schedule, step 5)") && Contains("master time 50 s"));
  const auto cooled = nlohmann::json::parse(slurp(dir / "br4" / "summary.json"));
  // From 283.15 K (the state at 50 s) to 253.15 K: a 30 K cooling.
  CHECK(cooled["selsing_cooling_K"].get<double>() == Approx(30.0).margin(1e-9));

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
  CHECK(c.stage.master_time_s == 50.0);
  CHECK(c.stepper.history.records == 5);
  CHECK(c.stepper.input_T_K == Approx(293.15 - 10.0).epsilon(1e-12));
  // Resuming from it ends with the run's final state, and it does not write t50 again.
  r = run_cli("resume a/checkpoints/t50.h5 --out b --threads 1 --checkpoint-at 45,70", dir);
  REQUIRE(r.exit_code == 0);
  CHECK(same_state(ck / "final.h5", dir / "b" / "checkpoints" / "final.h5"));
  CHECK_FALSE(fs::exists(dir / "b" / "checkpoints" / "t50.h5"));
  CHECK(fs::exists(dir / "b" / "checkpoints" / "t70.h5"));
  r = run_cli("run tiny.yaml --out c --checkpoint-at=-1", dir);
  CHECK(r.exit_code != 0);
  // A scenario without a schedule stage has no master time: refused, naming the option.
  std::string no_schedule = kTiny;
  const std::string sch = "  - schedule: {points: [[0, 293.15], [100, 273.15]], master_step_s: 10, relaxation: every_step,\n"
                          "               relax_max_iterations: 200}\n";
  no_schedule.replace(no_schedule.find(sch), sch.size(), "");
  write_text(dir / "relax.yaml", no_schedule);
  r = run_cli("run relax.yaml --out d --checkpoint-at 45", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--checkpoint-at") && Contains("schedule") && Contains("relax"));
  CHECK_FALSE(fs::exists(dir / "d" / "summary.json"));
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
  CHECK_THAT(r.out, Contains("elements:        400") && Contains("iteration:       2450") &&
                        Contains("history:         10 records") && Contains("scenario:        tiny") &&
                        Contains("format version:  " + std::to_string(dem::kCheckpointFormatVersion)) &&
                        Contains("temperature:") && Contains("broken:"));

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
  refused("version.h5", "versions 3 to " + std::to_string(dem::kCheckpointFormatVersion));
}
