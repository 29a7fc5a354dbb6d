// A run killed with SIGKILL (at random moments, and in the middle of a checkpoint write)
// resumes from the newest complete checkpoint of its folder and ends with the same bits as
// an uninterrupted run. The moments are drawn at random and reported on failure; whatever the
// moment, the final state must be the same.
#include "support/cli.hpp"

#include "checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <random>
#include <thread>

using namespace dem::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// 1,000 elements, 30 % inclusions, cooled by 60 K in 30 master steps; bonds break. A
// checkpoint at every advance (every 100 iterations requested, 340 per advance).
const char* kScenario = R"(name: kill
seed: 3
sample:
  build: {elements: 1000, box_side_m: 1.02e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.2e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 3.0e7}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900, sigma_f_mu_Pa: 1.0e9}
integrator: {local_damping: 0.3}
stages:
  - schedule: {points: [[0, 293.15], [300, 233.15]], master_step_s: 10, relaxation: every_step,
               relax_max_iterations: 300}
output: {every_iterations: 100}
)";

const char* kRunArgs[] = {"thermodem", "run", "kill.yaml", "--out", "a", "--threads", "1", "--checkpoint-every", "100",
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

struct Reference {
  fs::path dir;
};

// The uninterrupted run, once per test process.
const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    r.dir = scratch_dir("kill-reference");
    write_text(r.dir / "kill.yaml", kScenario);
    const pid_t pid = spawn_run(r.dir);
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    return r;
  }();
  return ref;
}

// Resumes the killed run in `dir` from its folder and compares with the reference.
void resume_and_compare(const fs::path& dir) {
  const CliResult r = run_cli("resume a --out b --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("resuming from"));
  const fs::path ref = reference().dir / "a";
  CHECK(physics(ref / "checkpoints" / "final.h5") == physics(dir / "b" / "checkpoints" / "final.h5"));
  CHECK(slurp(ref / "history.csv") == slurp(dir / "b" / "history.csv"));
  CHECK(slurp(ref / "breaks.csv") == slurp(dir / "b" / "breaks.csv"));
}

}  // namespace

TEST_CASE("a run killed with SIGKILL at random moments resumes to the same bits", "[cli][checkpoint][kill]") {
  reference();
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
    write_text(dir / "kill.yaml", kScenario);
    const fs::path folder = dir / "a" / "checkpoints";
    const pid_t pid = spawn_run(dir);
    REQUIRE(wait_for(pid, folder / "0.h5", 120));
    bool reached = false;
    for (int polls = 0; polls < 120000 && !reached; ++polls) {
      const auto numbered = numbered_iterations(folder);
      reached = !numbered.empty() && numbered.back() >= target;
      if (!reached) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(extra_s));
    const bool killed = kill_and_reap(pid);
    INFO("kill " << k << " after the checkpoint at iteration >= " << target << " + " << extra_s
                 << " s; killed: " << killed);
    REQUIRE(reached);
    REQUIRE(killed);
    CHECK_FALSE(fs::exists(folder / "final.h5"));
    resume_and_compare(dir);
  }
}

TEST_CASE("a run killed during a checkpoint write resumes from its newest complete checkpoint", "[cli][checkpoint][kill]") {
  reference();
  bool landed_in_write = false;
  for (int attempt = 0; attempt < 20 && !landed_in_write; ++attempt) {
    const fs::path dir = scratch_dir("kill-write");
    write_text(dir / "kill.yaml", kScenario);
    const fs::path folder = dir / "a" / "checkpoints";
    const pid_t pid = spawn_run(dir);
    REQUIRE(wait_for(pid, folder / "0.h5", 120));
    // Skip the first few writes so the kill lands in the middle of the run.
    const auto t_skip = Clock::now() + std::chrono::milliseconds(300 + 100 * attempt);
    while (Clock::now() < t_skip || !has_temporary(folder)) {
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) break;  // finished without a sighting
    }
    kill_and_reap(pid);
    landed_in_write = has_temporary(folder);  // the temporary survived: the write was cut short
    if (!landed_in_write) continue;
    INFO("attempt " << attempt);
    resume_and_compare(dir);
  }
  CHECK(landed_in_write);
}
