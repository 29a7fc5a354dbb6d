// `thermodem sweep`: a study from one file, N runs at a time, its tables the same whatever
// the job count, a failed run recorded while the others go on, and a sweep killed at any
// moment finished by the same command without repeating a finished run.
#include "support/sweep.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/scenario/sweep.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <random>
#include <set>
#include <sys/wait.h>
#include <thread>

using namespace dem::testing;
using Catch::Contains;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

double number(const std::string& field) { return std::stod(field); }

// The pids of the processes whose command line names `needle` (the run processes of a sweep
// folder).
std::vector<pid_t> processes_naming(const std::string& needle) {
  std::vector<pid_t> pids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) pids.push_back(std::stoi(name));
  }
  return pids;
}

// The run folders of `out` whose record says done, with the record's text.
std::map<std::string, std::string> done_records(const fs::path& out) {
  std::map<std::string, std::string> done;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "runs", ec)) {
    const fs::path r = e.path() / "sweep_run.json";
    if (!fs::exists(r)) continue;
    const std::string text = slurp(r);
    if (json::parse(text).at("status") == "done") done[e.path().filename().string()] = text;
  }
  return done;
}

}  // namespace

TEST_CASE("a sweep file is checked whole before any run starts: exit 2 naming the file and the key",
          "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep-errors");
  write_tiny_study(dir, kTinyVary);
  struct Case {
    const char* what;
    std::string body;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"an unknown top-level key", "vary: {seed: [1]}\nsett: {seed: 2}\n", {"sett", "scenario, set, vary"}},
      {"an empty list", "vary: {seed: []}\n", {"vary: seed", "non-empty list"}},
      {"a value that is not a list", "vary: {seed: 3}\n", {"vary: seed", "non-empty list"}},
      {"a key the scenario does not have", "vary: {sample.build.elemnts: [100, 200]}\n",
       {"vary: sample.build.elemnts", "unknown key", "elements"}},
      {"a bad value to set", "set: {sample.build.elements: -5}\n", {"set: sample.build.elements", ">= 8"}},
      {"a bad value among good ones", "vary: {sample.inclusions.volume_fraction: [0.1, 1.5]}\n",
       {"vary: sample.inclusions.volume_fraction[1]", "1.5"}},
      {"a list index the scenario does not have", "vary: {'stages[5].tensile.max_strain': [1e-4]}\n",
       {"stages[5].tensile.max_strain", "no list element [5]"}},
      {"a key both set and varied", "set: {seed: 3}\nvary: {seed: [1, 2]}\n", {"vary: seed", "also set"}},
      {"a value twice", "vary: {seed: [1, 2, 1]}\n", {"vary: seed[2]", "repeats"}},
  };
  for (const Case& c : cases) {
    SECTION(c.what) {
      write_text(dir / "sweep.yaml", "scenario: scen/base.yaml\n" + c.body);
      const CliResult r = run_cli("sweep sweep.yaml --out out", dir);
      INFO(r.err);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, Contains("sweep.yaml"));
      for (const std::string& e : c.expected) CHECK_THAT(r.err, Contains(e));
      CHECK_FALSE(fs::exists(dir / "out" / "runs"));
    }
  }
  SECTION("a bad --set on the command line") {
    write_text(dir / "sweep.yaml", std::string("scenario: scen/base.yaml\n") + kTinyVary);
    const CliResult r = run_cli("sweep sweep.yaml --out out --set sample.build.elemnts=200", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("--set sample.build.elemnts=200") && Contains("unknown key"));
    const CliResult v = run_cli("sweep sweep.yaml --out out --set seed=-3", dir);
    CHECK(v.exit_code == 2);
    CHECK_THAT(v.err, Contains("--set seed=-3") && Contains("seed"));
  }
  SECTION("a base scenario that is not there") {
    write_text(dir / "sweep.yaml", "scenario: scen/absent.yaml\nvary: {seed: [1]}\n");
    const CliResult r = run_cli("sweep sweep.yaml --out out", dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("sweep.yaml") && Contains("scen/absent.yaml") && Contains("not found"));
  }
}

TEST_CASE("every sweep file under scenarios/ expands and every override applies", "[cli][sweep]") {
  std::size_t sweeps = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(THERMODEM_SOURCE_DIR) / "scenarios")) {
    // A sweep file has a top-level `scenario:` key; a scenario file never has.
    const std::string text = slurp(e.path());
    if (e.path().extension() != ".yaml" || (text.rfind("scenario:", 0) != 0 && text.find("\nscenario:") == std::string::npos))
      continue;
    INFO(e.path());
    const dem::Sweep sw = dem::read_sweep(e.path());  // applies every override and validates every run's scenario
    CHECK_FALSE(sw.runs.empty());
    std::set<std::string> ids;
    for (const dem::SweepRun& r : sw.runs) ids.insert(r.id);
    CHECK(ids.size() == sw.runs.size());
    ++sweeps;
  }
  CHECK(sweeps >= 3);  // scenarios/paper/: Figures 9, 10-11, 14-16
}

TEST_CASE("a ~ in a vary list is the base scenario's value, and --set narrows a varied key to one value",
          "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep-narrow");
  write_tiny_study(dir, "vary:\n  sample.inclusions.volume_fraction: [~, 0.10]\n  seed: [1, 2]\n");
  const dem::Sweep all = dem::read_sweep(dir / "sweep.yaml");
  REQUIRE(all.runs.size() == 4);
  CHECK(all.runs[0].id == "volume_fraction=base_seed=1");
  CHECK(all.runs[3].id == "volume_fraction=0.10_seed=2");
  // The base's own 0.2 stays in the first runs' scenario; the others have 0.10.
  const dem::Scenario base_run = dem::parse_scenario(all.runs[0].scenario_text, "run 0", dir / "scen");
  const dem::Scenario other_run = dem::parse_scenario(all.runs[3].scenario_text, "run 3", dir / "scen");
  CHECK(base_run.sample.inclusions->volume_fraction == 0.2);
  CHECK(other_run.sample.inclusions->volume_fraction == 0.10);
  CHECK(other_run.seed == 2);
  const dem::Sweep narrowed = dem::read_sweep(dir / "sweep.yaml", {"seed=2", "sample.build.elements=320"});
  REQUIRE(narrowed.runs.size() == 2);
  CHECK(narrowed.runs[0].id == "volume_fraction=base_seed=2");
  CHECK(dem::parse_scenario(narrowed.runs[1].scenario_text, "n", dir / "scen").sample.build->elements == 320);
  // A run of the full study and the same run of a narrowed one have one scenario text.
  const dem::Sweep seed2 = dem::read_sweep(dir / "sweep.yaml", {"seed=2"});
  CHECK(seed2.runs[1].scenario_text == all.runs[3].scenario_text);
  const dem::Sweep base_only = dem::read_sweep(dir / "sweep.yaml", {"sample.inclusions.volume_fraction=~"});
  REQUIRE(base_only.runs.size() == 2);
  CHECK(base_only.runs[1].scenario_text == all.runs[1].scenario_text);
}

TEST_CASE("a sweep's runs, rows and groups: the tables are the same for any job count and thread count",
          "[cli][sweep][slow]") {
  const fs::path dir = scratch_dir("sweep-jobs");
  write_tiny_study(dir, kTinyVary);
  run_ok("sweep sweep.yaml --out one --jobs 1", dir);
  run_ok("sweep sweep.yaml --out two --jobs 2 --threads-per-run 2 --exact-threads", dir);
  check_same_tables(dir / "one", dir / "two");
  CHECK_THAT(slurp(dir / "two" / "runs" / "volume_fraction=0.10_seed=1" / "run.log"),
             Contains("--threads 2 --exact-threads"));

  // results.csv: a row per run in the sweep's order, its varied values, then its summary's scalars.
  const auto rows = read_csv(dir / "two" / "results.csv");
  REQUIRE(rows.size() == 5);
  const std::vector<std::string> ids{"volume_fraction=0.10_seed=1", "volume_fraction=0.10_seed=2",
                                     "volume_fraction=0.20_seed=1", "volume_fraction=0.20_seed=2"};
  CHECK(rows[0][0] == "run");
  CHECK(rows[0][1] == "sample.inclusions.volume_fraction [1]");
  CHECK(rows[0][2] == "seed [1]");
  const std::size_t E = column(rows, "E_M_Pa [Pa]"), alpha = column(rows, "alpha_M_per_K.mean [1/K]"),
                    broken = column(rows, "broken_bonds [1]"), status = column(rows, "status"),
                    T0 = column(rows, "stages.0.T_start_K [K]"), L = column(rows, "stages.0.L_end_m.x [m]"),
                    crack = column(rows, "crack_area_density_per_m [1/m]");
  for (std::size_t r = 0; r < ids.size(); ++r) {
    INFO(ids[r]);
    CHECK(rows[r + 1][0] == ids[r]);
    CHECK(rows[r + 1][status] == "done");
    const json s = json::parse(slurp(dir / "two" / "runs" / ids[r] / "summary.json"));
    CHECK(number(rows[r + 1][E]) == s["E_M_Pa"].get<double>());  // the same double, read back
    CHECK(number(rows[r + 1][alpha]) == s["alpha_M_per_K"]["mean"].get<double>());
    CHECK(rows[r + 1][broken] == std::to_string(s["broken_bonds"].get<long>()));
    CHECK(number(rows[r + 1][crack]) == s["crack_area_density_per_m"].get<double>());
    CHECK(number(rows[r + 1][T0]) == 723.15);
    CHECK(number(rows[r + 1][L]) == s["stages"][0]["L_end_m"]["x"].get<double>());
    CHECK(s["seed"] == (r % 2 == 0 ? 1 : 2));
  }
  // table.csv: one row per fraction, mean and sample standard deviation over the two seeds.
  const auto table = read_csv(dir / "two" / "table.csv");
  REQUIRE(table.size() == 3);
  CHECK(table[0][0] == "sample.inclusions.volume_fraction [1]");
  const std::size_t mean = column(table, "E_M_Pa.mean [Pa]"), sd = column(table, "E_M_Pa.sd [Pa]"),
                    count = column(table, "E_M_Pa.count [1]");
  for (std::size_t g = 0; g < 2; ++g) {
    const double a = number(rows[1 + 2 * g][E]), b = number(rows[2 + 2 * g][E]);
    CHECK(table[g + 1][0] == (g == 0 ? "0.10" : "0.20"));
    CHECK(number(table[g + 1][mean]) == Approx((a + b) / 2).epsilon(1e-15));
    CHECK(number(table[g + 1][sd]) == Approx(std::abs(a - b) / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(table[g + 1][count] == "2");
  }
  // timings.csv holds the wall times; results.h5 the rows of results.csv.
  const auto timings = read_csv(dir / "two" / "timings.csv");
  REQUIRE(timings.size() == 5);
  CHECK(number(timings[1][column(timings, "wall [s]")]) > 0);
  const CliResult h5 = run_command("h5ls -r two/results.h5", dir, "h5ls");
  CHECK_THAT(h5.out, Contains("/results/E_M_Pa") && Contains("/results/run"));
}

TEST_CASE("a sweep run's folder holds its exact scenario, which reruns alone", "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep-rerun");
  write_tiny_study(dir, "vary: {seed: [2]}\n");
  run_ok("sweep sweep.yaml --out out", dir);
  // From another folder: its material files resolve through the sweep folder's inputs/.
  const fs::path other = scratch_dir("sweep-rerun-alone");
  run_ok("run " + (dir / "out" / "runs" / "seed=2" / "scenario.yaml").string() + " --out res", other);
  json a = json::parse(slurp(dir / "out" / "runs" / "seed=2" / "summary.json"));
  json b = json::parse(slurp(other / "res" / "summary.json"));
  a.erase("wall_s");
  b.erase("wall_s");
  CHECK(a == b);
  CHECK(slurp(dir / "out" / "runs" / "seed=2" / "breaks.csv") == slurp(other / "res" / "breaks.csv"));
}

TEST_CASE("a sweep's failed run is recorded with its exit code and message, the others go on, exit 1 names it",
          "[cli][sweep]") {
  const fs::path dir = scratch_dir("sweep-failure");
  // A time step of 1 s passes the reader but not the engine's critical time step check.
  write_tiny_study(dir, "vary:\n  integrator.time_step_s: [5.0e-10, 1.0]\n  seed: [1, 2]\n");
  const CliResult r = run_cli("sweep sweep.yaml --out out --jobs 2", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("2 run(s) failed") && Contains("time_step_s=1.0_seed=1") &&
                        Contains("time_step_s=1.0_seed=2") && Contains("critical time step"));
  // Bad input fails again on a retry: the closing line says so rather than promising one.
  CHECK_THAT(r.err, Contains("those that exited 2 fail again until what their message names is fixed"));
  const auto rows = read_csv(dir / "out" / "results.csv");
  REQUIRE(rows.size() == 5);
  const std::size_t status = column(rows, "status"), code = column(rows, "exit_code [1]");
  CHECK(rows[1][status] == "done");
  CHECK(rows[2][status] == "done");
  CHECK(rows[3][status] == "failed");
  CHECK(rows[3][code] == "2");
  const auto failures = read_csv(dir / "out" / "failures.csv");
  REQUIRE(failures.size() == 3);
  CHECK_THAT(failures[1][2], Contains("critical time step"));
  const auto table = read_csv(dir / "out" / "table.csv");
  REQUIRE(table.size() == 3);
  CHECK(table[2][column(table, "failed [1]")] == "2");
  CHECK(table[2][column(table, "E_M_Pa.count [1]")] == "0");
  // Again: the finished runs are kept, the failed ones tried again (and fail again).
  const auto before = done_records(dir / "out");
  CHECK(before.size() == 2);
  const CliResult again = run_cli("sweep sweep.yaml --out out --jobs 2", dir);
  CHECK(again.exit_code == 1);
  CHECK_THAT(again.out, Contains("2 finished before (kept), 2 to run"));
  CHECK(done_records(dir / "out") == before);
}

TEST_CASE("a sweep killed at any moment is finished by the same command: no finished run repeated, the same tables",
          "[cli][sweep][kill][slow]") {
  const std::string vary = "vary:\n  sample.inclusions.volume_fraction: [0.10, 0.20]\n  seed: [1, 2, 3]\n";
  const fs::path ref = scratch_dir("sweep-kill-reference");
  write_tiny_study(ref, vary);
  run_ok("sweep sweep.yaml --out out --jobs 2", ref);

  std::mt19937_64 rng(std::random_device{}());
  for (int round = 0; round < 3; ++round) {
    const int signal = round < 2 ? SIGKILL : SIGTERM;  // SIGTERM: the sweep stops its runs itself
    // Placed by the sweep's progress, not by wall time: after 1 + 2 * round runs have finished,
    // then a random delay more (into the next runs, or their records' writing). The delay is at
    // most a quarter of the time per finished run so far (and 1.5 s), so that the sweep cannot
    // have ended before the signal on a fast machine: at least one whole run is still to come.
    const std::size_t after = 1 + 2 * static_cast<std::size_t>(round % 2);
    const fs::path dir = scratch_dir("sweep-kill-" + std::to_string(round));
    write_tiny_study(dir, vary);
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = spawn_cli({"sweep", "sweep.yaml", "--out", "out", "--jobs", round == 0 ? "1" : "2"}, dir, "sweep");
    REQUIRE(pid > 0);
    bool ended = false;
    for (int polls = 0; polls < 60000 && done_records(dir / "out").size() < after; ++polls) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    REQUIRE_FALSE(ended);
    const double per_run_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / static_cast<double>(after);
    const double extra_s = std::uniform_real_distribution<double>(0.0, std::min(1.5, 0.25 * per_run_s))(rng);
    std::this_thread::sleep_for(std::chrono::duration<double>(extra_s));
    ::kill(pid, signal);
    int status = 0;
    ::waitpid(pid, &status, 0);
    INFO("round " << round << ": signal " << signal << " after " << after << " runs + " << extra_s << " s");
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == signal);
    if (signal == SIGTERM) {  // it says so, writes the tables, and records no stopped run as failed
      CHECK_THAT(slurp(dir / "sweep.stderr"), Contains("sweep interrupted"));
      const auto rows = read_csv(dir / "out" / "results.csv");
      REQUIRE(rows.size() == 7);
      for (std::size_t r = 1; r < rows.size(); ++r) CHECK(rows[r][column(rows, "status")] != "failed");
    }
    // Its run processes die with it.
    const std::string needle = (dir / "out" / "runs").string();
    for (int polls = 0; polls < 400 && !processes_naming(needle).empty(); ++polls)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    CHECK(processes_naming(needle).empty());

    const auto finished = done_records(dir / "out");
    CHECK(finished.size() >= after);
    const CliResult again = run_ok("sweep sweep.yaml --out out --jobs 2", dir);
    CHECK_THAT(again.out, Contains(std::to_string(finished.size()) + " finished before (kept)"));
    const auto now = done_records(dir / "out");
    for (const auto& [id, record] : finished) CHECK(now.at(id) == record);  // not run again
    check_same_tables(ref / "out", dir / "out");
  }
}

namespace {

// kTinyScenario's sample cooled by 100 K through a schedule of 40 master steps instead (about
// 6,000 iterations, a few seconds): the kind of stage that writes checkpoints today.
std::string schedule_scenario() {
  std::string s = kTinyScenario;
  s = s.substr(0, s.find("reference:"));
  return s + "integrator: {local_damping: 0.3}\ntemperature: {initial_K: 723.15}\nstages:\n"
             "  - schedule: {points: [[0, 723.15], [400, 623.15]], master_step_s: 10, relax_max_iterations: 100}\n"
             "output: {every_iterations: 200}\n";
}

std::vector<std::byte> physics(const fs::path& file) {
  dem::Checkpoint c = dem::read_checkpoint(file);
  c.meta = {};
  c.engine.settings.threads = 0;
  return dem::serialize_checkpoint(c);
}

}  // namespace

TEST_CASE("a sweep killed mid-run continues that run from its newest checkpoint", "[cli][sweep][kill][checkpoint]") {
  const std::string vary = "vary: {seed: [1, 2]}\n";
  const fs::path ref = scratch_dir("sweep-resume-reference");
  write_tiny_study(ref, vary, schedule_scenario());
  run_ok("sweep sweep.yaml --out out --jobs 1", ref);

  const fs::path dir = scratch_dir("sweep-resume");
  write_tiny_study(dir, vary, schedule_scenario());
  const pid_t pid =
      spawn_cli({"sweep", "sweep.yaml", "--out", "out", "--jobs", "1", "--checkpoint-seconds", "0.02"}, dir, "sweep");
  REQUIRE(pid > 0);
  // Kill once the first run has written a timed checkpoint (a numbered one past iteration 0; not
  // final.h5). A run takes about 0.3 s on a quiet machine: with a checkpoint every 0.02 s the first
  // comes early in it, and the kill (polled every 5 ms) lands long before its end.
  const fs::path checkpoints = dir / "out" / "runs" / "seed=1" / "checkpoints";
  auto timed = [&] {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(checkpoints, ec)) {
      const std::string stem = e.path().stem().string();
      n += e.path().extension() == ".h5" && stem != "0" && stem != "final" &&
           stem.find_first_not_of("0123456789") == std::string::npos;
    }
    return n;
  };
  bool ended = false;
  for (int polls = 0; polls < 60000 && timed() < 1 && !ended; ++polls) {
    int status = 0;
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  REQUIRE_FALSE(ended);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  REQUIRE_FALSE(fs::exists(checkpoints / "final.h5"));
  const CliResult again = run_ok("sweep sweep.yaml --out out --jobs 1", dir);
  CHECK_THAT(again.out, Contains("0 finished before (kept), 2 to run (1 with checkpoints)"));
  const auto timings = read_csv(dir / "out" / "timings.csv");
  CHECK(timings[1][column(timings, "resumed")] == "true");
  CHECK(timings[2][column(timings, "resumed")] == "false");
  CHECK_THAT(slurp(dir / "out" / "runs" / "seed=1" / "run.log"), Contains("resumed from"));
  // The resumed run ends in the uninterrupted run's state, bit for bit.
  CHECK(physics(ref / "out" / "runs" / "seed=1" / "checkpoints" / "final.h5") == physics(checkpoints / "final.h5"));
  // Its summary (a resumed run writes the uninterrupted run's summary, wall times in
  // timings.json) and so the tables, byte for byte.
  CHECK(slurp(ref / "out" / "runs" / "seed=1" / "summary.json") == slurp(dir / "out" / "runs" / "seed=1" / "summary.json"));
  check_same_tables(ref / "out", dir / "out");
}

TEST_CASE("a sweep folder holds one sweep: another scenario in a run folder is exit 2 unless --force, "
          "and a second sweep into a busy folder stops at once",
          "[cli][sweep][slow]") {
  const fs::path dir = scratch_dir("sweep-folder");
  write_tiny_study(dir, "vary: {seed: [1, 2]}\n");
  run_ok("sweep sweep.yaml --out out", dir);
  const auto before = done_records(dir / "out");
  REQUIRE(before.size() == 2);
  // The same sweep again: nothing to run.
  const CliResult same = run_cli("sweep sweep.yaml --out out", dir);
  CHECK(same.exit_code == 0);
  CHECK_THAT(same.out, Contains("2 finished before (kept), 0 to run"));
  // An edited sweep file gives the runs other scenarios.
  write_text(dir / "sweep.yaml", "scenario: scen/base.yaml\nset: {sample.build.elements: 320}\nvary: {seed: [1, 2]}\n");
  const CliResult other = run_cli("sweep sweep.yaml --out out", dir);
  CHECK(other.exit_code == 2);
  CHECK_THAT(other.err, Contains("2 run folder(s) hold another scenario") && Contains("seed=1") && Contains("--force"));
  CHECK(done_records(dir / "out") == before);
  const CliResult forced = run_cli("sweep sweep.yaml --out out --force", dir);
  CHECK(forced.exit_code == 0);
  CHECK_THAT(forced.out, Contains("0 finished before (kept), 2 to run"));
  CHECK(json::parse(slurp(dir / "out" / "runs" / "seed=1" / "summary.json"))["elements"] == 320);
  // A second sweep while one runs.
  const pid_t pid = spawn_cli({"sweep", "sweep.yaml", "--out", "busy"}, dir, "first");
  REQUIRE(pid > 0);
  while (!fs::exists(dir / "busy" / "results.csv")) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const CliResult second = run_cli("sweep sweep.yaml --out busy", dir);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(second.exit_code == 2);
  CHECK_THAT(second.err, Contains("another sweep is running in this folder"));
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
}

#ifdef THERMODEM_MPIEXEC
namespace {

// `mpirun -np N thermodem ARGS` in `dir` (as root it needs --allow-run-as-root; on this
// machine's two cores three ranks need --oversubscribe). In the ASan build the ranks run
// without leak checking: Open MPI 4.1 (Debian 12) exits with what MPI_Init allocated still
// held, partly from its components, unloaded by then, so no suppression can name them. The
// sweep's own code is leak-checked by the --jobs tests.
CliResult run_mpi(int ranks, const std::string& args, const fs::path& dir) {
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
#ifdef THERMODEM_SANITIZED
  const std::string env = " -x LSAN_OPTIONS=detect_leaks=0";
#else
  const std::string env;
#endif
  return run_command("'" THERMODEM_MPIEXEC "'" + root + env + " --oversubscribe -np " + std::to_string(ranks) +
                         " '" THERMODEM_BINARY "' " + args,
                     dir, "mpirun-" + std::to_string(ranks));
}

}  // namespace

TEST_CASE("a sweep under mpirun -np 2 and -np 3 gives the tables of --jobs 2", "[cli][sweep][mpi][slow]") {
  const fs::path dir = scratch_dir("sweep-mpi");
  write_tiny_study(dir, kTinyVary);
  run_ok("sweep sweep.yaml --out jobs --jobs 2", dir);
  for (int ranks : {2, 3}) {
    const std::string out = "np" + std::to_string(ranks);
    const CliResult r = run_mpi(ranks, "sweep sweep.yaml --out " + out, dir);
    INFO(ranks << " ranks: " << r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("on " + std::to_string(ranks) + " MPI ranks"));
    check_same_tables(dir / "jobs", dir / out);
    // The runs went to the other ranks too (rank 0 hands them out as ranks become free).
    const auto timings = read_csv(dir / out / "timings.csv");
    std::set<std::string> ranks_used;
    for (std::size_t k = 1; k < timings.size(); ++k) ranks_used.insert(timings[k][column(timings, "rank [1]")]);
    CHECK(ranks_used.size() > 1);
  }
  // A failed run under MPI: recorded the same, and every rank ends with exit code 1.
  const fs::path failing = scratch_dir("sweep-mpi-failure");
  write_tiny_study(failing, "vary:\n  integrator.time_step_s: [5.0e-10, 1.0]\n");
  const CliResult r = run_mpi(2, "sweep sweep.yaml --out out", failing);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("time_step_s=1.0") && Contains("critical time step"));
  const auto rows = read_csv(failing / "out" / "results.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[1][column(rows, "status")] == "done");
  CHECK(rows[2][column(rows, "status")] == "failed");
}
#endif
