// `thermodem bench-threads`: iterations/s on each thread count, on the machine as it is and with
// a core kept busy by a process the command starts and stops itself. A count is measured as a
// scenario's `threads` means it (Engine::set_threads: at most that many, as many as measure
// fastest), and the `--exact` counts on exactly that many threads (Engine::pin_threads), the
// fixed counts the sized ones are compared against.
#include "cli/bench_support.hpp"
#include "cli/commands.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace thermodem {
namespace {

using Clock = std::chrono::steady_clock;

// The busy processes' ids, for the signal handler (a plain array: async-signal-safe).
constexpr int kMaxBusy = 64;
volatile sig_atomic_t busy_pids[kMaxBusy] = {};

void kill_busy_and_exit(int sig) {
  for (int k = 0; k < kMaxBusy; ++k)
    if (busy_pids[k] > 0) kill(static_cast<pid_t>(busy_pids[k]), SIGKILL);
  signal(sig, SIG_DFL);
  raise(sig);
}

// `count` processes that each spin on a core (as `python3 -c "while True: pass"` does) while the
// object lives. Each dies with this process too (PR_SET_PDEATHSIG), and on SIGINT or SIGTERM
// the handler kills them; the destructor kills and reaps them.
class BusyCores {
 public:
  explicit BusyCores(int count) {
    signal(SIGINT, kill_busy_and_exit);
    signal(SIGTERM, kill_busy_and_exit);
    const pid_t parent = getpid();
    for (int k = 0; k < count && k < kMaxBusy; ++k) {
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("bench-threads: cannot start a busy process (fork failed)");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(0);
        for (;;) asm volatile("" ::: "memory");
      }
      busy_pids[k] = pid;
      pids_.push_back(pid);
    }
  }
  ~BusyCores() {
    for (std::size_t k = 0; k < pids_.size(); ++k) {
      kill(pids_[k], SIGKILL);
      waitpid(pids_[k], nullptr, 0);
      busy_pids[k] = 0;
    }
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
  }
  BusyCores(const BusyCores&) = delete;
  BusyCores& operator=(const BusyCores&) = delete;
  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  std::vector<pid_t> pids_;
};

std::string load_average() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return "load average unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "load average %.2f, %.2f, %.2f", l[0], l[1], l[2]);
  return buf;
}

// One cell's team: `threads` as a scenario's `threads`, or exactly that many (`pinned`).
struct Team {
  int threads = 1;
  bool pinned = false;
  // A fixed count: pinned, or 1 (which set_threads does not size either).
  bool fixed() const { return pinned || threads == 1; }
  std::string name() const { return (pinned ? "exactly " : "threads ") + std::to_string(threads); }
};

struct Cell {
  double iterations_per_s = 0;
  std::uint64_t hash = 0;
  int kept = 0;  // the size a measured team kept last (0: fixed)
  std::size_t rounds = 0;
};

// One engine per thread count, each `warmup` iterations, then `rounds` rounds that run every
// engine in turn for its share of `timed` iterations, so that a drift of the machine's speed
// hits them alike; per engine the median rate over the rounds, and the state hash after all.
std::vector<Cell> run_cells(const dem::SampleGeometry& g, const std::vector<Team>& teams, std::size_t warmup,
                            std::size_t timed, int rounds) {
  std::vector<std::unique_ptr<dem::Engine>> engines;
  for (const Team& t : teams) {
    engines.push_back(bench_engine_for(g, t.threads, true, t.pinned));
    engines.back()->iterate(warmup);
  }
  std::vector<std::vector<double>> rates(teams.size());
  for (int r = 0; r < rounds; ++r) {
    const std::size_t block = timed * static_cast<std::size_t>(r + 1) / static_cast<std::size_t>(rounds) -
                              timed * static_cast<std::size_t>(r) / static_cast<std::size_t>(rounds);
    for (std::size_t k = 0; k < engines.size(); ++k) {
      const auto t0 = Clock::now();
      engines[k]->iterate(block);
      rates[k].push_back(static_cast<double>(block) / std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  std::vector<Cell> cells;
  for (std::size_t k = 0; k < engines.size(); ++k) {
    std::sort(rates[k].begin(), rates[k].end());
    Cell c;
    c.iterations_per_s = rates[k][rates[k].size() / 2];
    c.hash = state_hash(engines[k]->elements());
    if (engines[k]->team_sizer().adapts()) {
      c.kept = engines[k]->team_sizer().kept();
      c.rounds = engines[k]->team_sizer().rounds();
    }
    cells.push_back(c);
  }
  return cells;
}

struct Options {
  std::vector<std::size_t> sizes{2000, 10000, 100000};
  std::vector<int> threads{0, 1, 2};
  std::vector<int> exact{2};
  double seconds = 4.0;
  int rounds = 5;
  int busy = 1;
  std::string sample_dir;
};

// The teams of the cells: the `--threads` counts as a scenario's `threads`, then the `--exact`
// counts pinned.
std::vector<Team> teams_of(const Options& o) {
  std::vector<Team> teams;
  for (int t : o.threads) teams.push_back({t, false});
  for (int t : o.exact) teams.push_back({t, true});
  return teams;
}

// What one load's cells say against the targets.
struct Verdict {
  bool within = true;     // threads 0 within 10 % of the best fixed count (or not measured)
  bool not_slower = true;  // busy: threads 2 not below threads 1 (or not measured)
};

// Prints the load's ratios: threads 0 against the best fixed count, and with a core busy the
// sized and the pinned 2 threads against 1.
Verdict print_ratios(const std::vector<Team>& teams, const std::vector<Cell>& cells, bool loaded) {
  double best_fixed = 0, adaptive = 0, on_one = 0, on_two = 0, exactly_two = 0;
  for (std::size_t k = 0; k < teams.size(); ++k) {
    const Team& t = teams[k];
    const double r = cells[k].iterations_per_s;
    if (t.fixed()) best_fixed = std::max(best_fixed, r);
    if (t.threads == 0 && !t.pinned) adaptive = r;
    if (t.threads == 1) on_one = std::max(on_one, r);
    if (t.threads == 2) (t.pinned ? exactly_two : on_two) = r;
  }
  Verdict v;
  if (adaptive > 0 && best_fixed > 0) {
    v.within = adaptive >= 0.9 * best_fixed;
    std::printf("    threads 0 against the best fixed count: %.3f (target >= 0.90: %s)\n", adaptive / best_fixed,
                v.within ? "yes" : "NO");
  }
  if (loaded && on_one > 0 && on_two > 0) {
    v.not_slower = on_two >= on_one;
    std::printf("    threads 2 against 1 with a core busy: %.3f\n", on_two / on_one);
  }
  if (loaded && on_one > 0 && exactly_two > 0)
    std::printf("    exactly 2 against 1 with a core busy: %.3f\n", exactly_two / on_one);
  return v;
}

// For each size: the iteration count that takes about `seconds` on one thread (from a short
// one-thread run), then every team quiet and loaded on that count (so that all the final
// states must agree), a quarter of it as warm-up, the timed part in rounds (run_cells).
void bench_threads(const Options& o) {
  const std::vector<Team> teams = teams_of(o);
  std::string names;
  for (const Team& t : teams) names += (names.empty() ? "" : ", ") + t.name();
  std::printf("bench-threads: iterations/s (breaking, the bench glass) on %s (\"threads N\": at most N, as many as "
              "measure fastest, as --threads runs; \"exactly N\": pinned); \"busy\": %d process(es) spinning, "
              "started and stopped here\n",
              names.c_str(), o.busy);
  bool all_identical = true, all_within = true, all_not_slower = true;
  for (std::size_t n : o.sizes) {
    const BenchSample sample = bench_sample(n, o.sample_dir);
    const dem::SampleGeometry& g = sample.geometry;
    const double bonds = static_cast<double>(sample.stats.bonds);
    const Cell probe =
        run_cells(g, {Team{1, true}}, 3, std::max<std::size_t>(5, 2000000 / std::max<std::size_t>(n, 1)), 1).front();
    const auto timed = static_cast<std::size_t>(std::ceil(o.seconds * probe.iterations_per_s));
    const std::size_t warmup = std::max<std::size_t>(timed / 4, 10);
    std::printf("elements %zu: bonds %zu; %zu warm-up and %zu timed iterations per cell\n", n, sample.stats.bonds,
                warmup, timed);
    std::fflush(stdout);
    std::uint64_t first_hash = 0;
    bool have_hash = false;
    for (const bool loaded : {false, true}) {
      std::unique_ptr<BusyCores> busy;
      if (loaded) {
        busy = std::make_unique<BusyCores>(o.busy);
        usleep(500000);  // the scheduler places the busy process
      }
      std::printf("  %s (%s):\n", loaded ? "busy" : "quiet", load_average().c_str());
      const std::vector<Cell> cells = run_cells(g, teams, warmup, timed, o.rounds);
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const Cell& c = cells[k];
        if (!have_hash) first_hash = c.hash, have_hash = true;
        all_identical = all_identical && c.hash == first_hash;
        std::printf("    %s: %10.1f iterations/s, %.3e bond-updates/s, state hash %016llx", teams[k].name().c_str(),
                    c.iterations_per_s, c.iterations_per_s * bonds, static_cast<unsigned long long>(c.hash));
        if (c.kept > 0) std::printf(" (kept %d threads after %zu rounds)", c.kept, c.rounds);
        std::printf("\n");
        std::fflush(stdout);
      }
      const Verdict v = print_ratios(teams, cells, loaded);
      all_within = all_within && v.within;
      all_not_slower = all_not_slower && v.not_slower;
      if (busy) {
        std::string ids;
        for (pid_t p : busy->pids()) ids += " " + std::to_string(p);
        busy.reset();
        std::printf("    busy process(es)%s stopped and reaped\n", ids.c_str());
      }
    }
  }
  std::printf("final states bit-identical across thread counts and loads: %s\n", all_identical ? "yes" : "NO");
  std::printf("threads 0 within 10 %% of the best fixed count everywhere: %s\n", all_within ? "yes" : "NO");
  std::printf("threads 2 never below 1 with a core busy: %s\n", all_not_slower ? "yes" : "no");
  if (!all_identical) throw std::runtime_error("thread counts gave different states");
}

}  // namespace

void add_bench_threads_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "bench-threads", "iterations/s on each thread count (as --threads: at most N, sized by measurement) and "
                       "exact count, quiet and with cores kept busy by processes it starts and stops; state hashes "
                       "compared across all of them");
  auto o = std::make_shared<Options>();
  cmd->add_option("--elements", o->sizes, "sample sizes (the bench cubes of `thermodem bench`)")->capture_default_str();
  cmd->add_option("--threads", o->threads, "thread counts as `thermodem run --threads` takes them: at most N, as "
                                          "many as measure fastest (0: up to all the CPUs)")
      ->capture_default_str()
      ->check(CLI::Range(0, dem::kMaxThreads));
  cmd->add_option("--exact", o->exact, "thread counts run on exactly that many threads, not sized (the fixed "
                                        "counts threads 0 is compared against, with threads 1)")
      ->capture_default_str()
      ->check(CLI::Range(1, dem::kMaxThreads));
  cmd->add_option("--seconds", o->seconds, "timed length of each cell, as one thread runs it quiet [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rounds", o->rounds, "rounds over the thread counts in turn, each a share of the timed "
                                         "iterations (median quoted)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--busy", o->busy, "processes spinning during the \"busy\" half")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxBusy));
  cmd->add_option("--samples", o->sample_dir,
                  "folder of reusable sample files bench_<N>.h5 (as `thermodem bench --samples`)");
  cmd->callback([&exit_code, o] { exit_code = guarded([&] { bench_threads(*o); }); });
}

}  // namespace thermodem
