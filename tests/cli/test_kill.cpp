// A run killed with SIGKILL (at random moments, and in the middle of a checkpoint write), in a
// schedule stage, a dilatometry or a destructive tensile test, resumes from the newest complete
// checkpoint of its folder (into another folder, or in place) and ends with the same bits and
// the same outputs, byte for byte, as an uninterrupted run. The moments are drawn at random and
// reported on failure; whatever the moment, the results must be the same.
#include "support/cli.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <map>
#include <random>
#include <thread>

using namespace dem::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// 1,000 elements, 30 % inclusions, cooled by 60 K in 30 master steps; bonds break. A
// checkpoint at every advance (every 100 iterations requested, 340 per advance).
const std::string kSample = R"(seed: 3
sample:
  build: {elements: 1000, box_side_m: 1.02e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.2e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 3.0e7}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900, sigma_f_mu_Pa: 1.0e9}
integrator: {local_damping: 0.3}
)";
const std::string kScenario = "name: kill\n" + kSample + R"(stages:
  - schedule: {points: [[0, 293.15], [300, 233.15]], master_step_s: 10, relaxation: every_step,
               relax_max_iterations: 300}
output: {every_iterations: 100}
)";

// The same sample cooled by 100 K at 0.05 K per iteration (bonds break: the first at about
// 360 K), relaxed, then pulled apart until the stress drops (a destructive test: more bonds
// break) and held. A checkpoint every 100 iterations: 2,000 of cooling, 200 of relaxation,
// then the tensile test's.
const std::string kStagesScenario = "name: kill-stages\n" + kSample + R"(temperature: {initial_K: 393.15}
stages:
  - dilatometry:
      delta_T_K: -100
      dT_per_iteration_K: 0.05
      relax_iterations: 200
      fits: [{key: alpha_hot_per_K, from_K: 393.15, to_K: 343.15}, {key: alpha_cold_per_K, from_K: 343.15, to_K: 293.15}]
  - tensile: {displacement_per_iteration_m: 1.0e-10, max_strain: 2.0e-3, hold_iterations: 200, stop_at_failure: false}
output: {every_iterations: 50}
)";

const char* const kRunArgs[] = {"thermodem", "run", "kill.yaml", "--out", "a", "--threads", "1", "--checkpoint-every", "100",
                                "--keep", "3", nullptr};

// Starts `thermodem run ...` in `dir` as a child process (output to files in `dir`).
pid_t spawn_run(const fs::path& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    const int out = ::open("run.stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open("run.stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || in < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(THERMODEM_BINARY, const_cast<char* const*>(kRunArgs));
    ::_exit(127);
  }
  REQUIRE(pid > 0);
  return pid;
}

// Kills and reaps; true when the signal ended it (false: it had already finished).
bool kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

bool has_temporary(const fs::path& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().filename().string().find(".h5.tmp-") != std::string::npos) return true;
  return false;
}

// Waits (polling) until `file` exists; false when the child `pid` ended first or after
// `timeout_s`.
bool wait_for(pid_t pid, const fs::path& file, double timeout_s) {
  const auto t0 = Clock::now();
  while (!fs::exists(file)) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    if (std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::vector<std::byte> physics(const fs::path& file) {
  dem::Checkpoint c = dem::read_checkpoint(file);
  c.meta = {};
  c.engine.settings.threads = 0;
  return dem::serialize_checkpoint(c);
}

// The iterations of the numbered checkpoints in `folder`, ascending.
std::vector<std::uint64_t> numbered_iterations(const fs::path& folder) {
  std::vector<std::uint64_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".h5" && !stem.empty() && stem.find_first_not_of("0123456789") == std::string::npos)
      out.push_back(std::stoull(stem));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The uninterrupted run of `scenario`, once per test process and scenario.
fs::path reference(const std::string& scenario) {
  static std::map<std::string, fs::path> done;
  if (done.count(scenario)) return done[scenario];
  const fs::path dir = scratch_dir(std::string("kill-reference-") + std::to_string(done.size()));
  write_text(dir / "kill.yaml", scenario);
  const pid_t pid = spawn_run(dir);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  return done[scenario] = dir;
}

bool has_tmp_or_partial(const fs::path& folder) {
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos || name.find(".partial") != std::string::npos) return true;
  }
  return false;
}

// Resumes the killed run in `dir` from its folder (into b, or in place) and compares the
// state and every output with the reference's.
void resume_and_compare(const fs::path& dir, const std::string& scenario, bool in_place) {
  const std::string out = in_place ? "a" : "b";
  const CliResult r = run_cli("resume a --out " + out + " --threads 1 --checkpoint-every 100 --keep 3", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("resuming from"));
  const fs::path ref = reference(scenario) / "a";
  CHECK(physics(ref / "checkpoints" / "final.h5") == physics(dir / out / "checkpoints" / "final.h5"));
  for (const char* f : {"summary.json", "timeseries.csv", "timeseries.h5", "breaks.csv", "history.csv", "history.h5"}) {
    INFO(f);
    CHECK(fs::exists(ref / f) == fs::exists(dir / out / f));
    CHECK(slurp(ref / f) == slurp(dir / out / f));
  }
  CHECK_FALSE(has_tmp_or_partial(dir / out));
  if (!in_place) CHECK_FALSE(has_temporary(dir / "a" / "checkpoints"));  // the killed writer's is gone too
}

// Kills a run of `scenario` once a checkpoint at or past iteration `target` exists, `extra_s`
// later; returns false when it ended first. The run folder is dir/a.
bool kill_at(const fs::path& dir, const std::string& scenario, std::uint64_t target, double extra_s) {
  write_text(dir / "kill.yaml", scenario);
  const fs::path folder = dir / "a" / "checkpoints";
  const pid_t pid = spawn_run(dir);
  REQUIRE(wait_for(pid, folder / "0.h5", 120));
  bool reached = false;
  for (int polls = 0; polls < 300000 && !reached; ++polls) {
    const auto numbered = numbered_iterations(folder);
    reached = !numbered.empty() && numbered.back() >= target;
    if (!reached) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(extra_s));
  const bool killed = kill_and_reap(pid);
  INFO("after the checkpoint at iteration >= " << target << " + " << extra_s << " s; killed: " << killed);
  REQUIRE(reached);
  return killed && !fs::exists(folder / "final.h5");
}

// Kills a run of `scenario` while it writes a checkpoint at or past `from_iteration` (a
// temporary checkpoint file is in the folder and survives the kill). Returns false when no
// attempt landed inside a write.
bool kill_in_write(const fs::path& dir, const std::string& scenario, std::uint64_t from_iteration) {
  write_text(dir / "kill.yaml", scenario);
  const fs::path folder = dir / "a" / "checkpoints";
  const pid_t pid = spawn_run(dir);
  REQUIRE(wait_for(pid, folder / "0.h5", 120));
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;  // finished without a sighting
    const auto numbered = numbered_iterations(folder);
    if (!numbered.empty() && numbered.back() >= from_iteration && has_temporary(folder)) break;
  }
  kill_and_reap(pid);
  return has_temporary(folder);  // the temporary survived: the write was cut short
}

}  // namespace

TEST_CASE("a run killed with SIGKILL at random moments resumes to the same bits", "[cli][checkpoint][kill][slow]") {
  reference(kScenario);
  // The moments are placed by the run's progress, not by wall time, so a loaded machine does
  // not let the run finish first: wait until a checkpoint at or past a random iteration of the
  // first, middle or last third exists, then a random 0-40 ms more, then SIGKILL.
  constexpr std::uint64_t kIterations = 10200;
  std::mt19937_64 rng(std::random_device{}());
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t target = static_cast<std::uint64_t>(
        kIterations * (0.05 + 0.3 * k + std::uniform_real_distribution<double>(0.0, 0.25)(rng)));
    const double extra_s = std::uniform_real_distribution<double>(0.0, 0.04)(rng);
    const fs::path dir = scratch_dir("kill-" + std::to_string(k));
    INFO("kill " << k << " after iteration " << target << " + " << extra_s << " s");
    REQUIRE(kill_at(dir, kScenario, target, extra_s));
    resume_and_compare(dir, kScenario, k == 1);
  }
}

TEST_CASE("a run killed during a checkpoint write resumes from its newest complete checkpoint", "[cli][checkpoint][kill][slow]") {
  reference(kScenario);
  bool landed_in_write = false;
  for (int attempt = 0; attempt < 20 && !landed_in_write; ++attempt) {
    const fs::path dir = scratch_dir("kill-write");
    landed_in_write = kill_in_write(dir, kScenario, 1000 + 340 * attempt);
    if (!landed_in_write) continue;
    INFO("attempt " << attempt);
    resume_and_compare(dir, kScenario, false);
  }
  CHECK(landed_in_write);
}

TEST_CASE("a run killed in a dilatometry or a destructive tensile test resumes to the same bits and outputs",
          "[cli][checkpoint][kill][slow]") {
  const fs::path ref = reference(kStagesScenario) / "a";
  const auto summary = nlohmann::json::parse(slurp(ref / "summary.json"));
  REQUIRE(summary["stages"][0]["broken_bonds"].get<long>() > 0);  // the cooling cracks it
  REQUIRE(summary["stages"][1]["failed"] == true);                // the test sees the stress drop
  const std::uint64_t tensile_start = summary["stages"][0]["iterations"];  // 2,200
  const std::uint64_t end = summary["iterations"];
  std::mt19937_64 rng(std::random_device{}());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // In the ramp, in the relaxation, in the tensile test (loading or hold); the last in place.
  const std::uint64_t targets[] = {static_cast<std::uint64_t>(200 + 1600 * u(rng)),
                                   static_cast<std::uint64_t>(2000 + 150 * u(rng)),
                                   tensile_start + static_cast<std::uint64_t>((end - tensile_start) * (0.1 + 0.7 * u(rng)))};
  for (int k = 0; k < 3; ++k) {
    const fs::path dir = scratch_dir("kill-stages-" + std::to_string(k));
    const double extra_s = 0.03 * u(rng);
    INFO("kill " << k << " after iteration " << targets[k] << " + " << extra_s << " s (tensile from " << tensile_start
                 << ", end " << end << ")");
    REQUIRE(kill_at(dir, kStagesScenario, targets[k], extra_s));
    if (k == 2) {  // killed in the tensile test: its batch log has the finished dilatometry's results
      const std::string log = slurp(dir / "run.stdout");
      CHECK_THAT(log, Catch::Contains("dilatometry -100.0 K: alpha_M = (") && Catch::Contains("alpha_hot_per_K: regression") &&
                          Catch::Contains("alpha_cold_per_K: regression") && Catch::Contains(" bonds broke, the first at T = "));
      CHECK_THAT(log, !Catch::Contains("tensile to eps_xx") && !Catch::Contains(" iterations in "));
    }
    resume_and_compare(dir, kStagesScenario, k == 2);
  }
  // During a checkpoint write, in the dilatometry and in the tensile test.
  for (const std::uint64_t from : {std::uint64_t{600}, tensile_start + 100}) {
    bool landed = false;
    for (int attempt = 0; attempt < 10 && !landed; ++attempt) {
      const fs::path dir = scratch_dir("kill-stages-write");
      landed = kill_in_write(dir, kStagesScenario, from + 100 * attempt);
      INFO("from iteration " << from << ", attempt " << attempt);
      if (landed) resume_and_compare(dir, kStagesScenario, false);
    }
    CHECK(landed);
  }
}
