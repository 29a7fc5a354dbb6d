// `thermodem sweep SWEEP.yaml --out DIR [--jobs N]`: a study from one file (scenario/sweep.hpp):
// its folder prepared (the finished runs kept), its runs N at a time as child processes
// (sweep_runs.hpp, sweep_schedule.hpp), the same under `mpirun -np N` (sweep_comm.hpp), its
// tables (sweep_tables.hpp) and its closing report.
#include "cli/commands.hpp"
#include "driver/atomic_file.hpp"
#include "driver/continued_outputs.hpp"
#include "driver/run.hpp"
#include "driver/run_folder.hpp"
#include "driver/sweep_comm.hpp"
#include "driver/sweep_schedule.hpp"
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/scenario/input_files.hpp"
#include "thermodem/scenario/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fcntl.h>
#include <fstream>
#include <map>
#include <sched.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <thread>
#include <unistd.h>

namespace thermodem {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

struct SweepOptions {
  std::string file, out;
  int jobs = 0;  // 0: the CPUs this process may use / threads per run (1 per rank under MPI)
  int threads = 1;
  bool exact_threads = false;
  double checkpoint_seconds = 60;
  bool force = false, dry_run = false;
  bool no_sample_cache = false;  // the runs build their samples without DIR/samples/
  std::vector<std::string> sets;  // --set KEY=VALUE, after the file's set:
};

extern "C" void on_signal(int s) { g_sweep_signal = s; }

// SIGINT, SIGTERM and SIGHUP end the sweep in order: its runs stopped (they continue on the
// next invocation), the tables written, then the signal's default action.
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int s : kSignals) sigaction(s, &sa, &old_[index(s)]);
  }
  ~SignalGuard() {
    for (int s : kSignals) sigaction(s, &old_[index(s)], nullptr);
  }
  [[noreturn]] static void reraise() {
    const int s = g_sweep_signal;
    std::signal(s, SIG_DFL);
    std::raise(s);
    std::_Exit(128 + s);
  }

 private:
  static constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
  static std::size_t index(int s) { return s == SIGINT ? 0 : s == SIGTERM ? 1 : 2; }
  struct sigaction old_[3];
};

// DIR/.lock, held while the sweep runs: a second sweep into the same folder stops at once.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path file = dir / ".lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open " + file.string());
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw std::invalid_argument("--out " + dir.string() + ": another sweep is running in this folder (" +
                                  file.string() + " is locked)");
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// The files the base scenario names, copied once into DIR/inputs/<stem>-<content hash><ext>,
// so that every run's scenario names them as ../../inputs/... from its folder; beside each, the
// original's absolute path (dem::input_origin_file), which the runs' messages name.
class Inputs {
 public:
  explicit Inputs(const fs::path& dir) : dir_(dir / "inputs") {}
  std::string relocate(const std::string& key, const fs::path& file) {
    if (auto it = names_.find(file); it != names_.end()) return "../../inputs/" + it->second;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw dem::ScenarioError(key + ": file not found: " + file.string());
    const std::string name = file.stem().string() + "-" + content_hash(read_file(file)) + file.extension().string();
    fs::create_directories(dir_);
    if (!fs::is_regular_file(dir_ / name, ec)) {
      dem::write_atomically(dir_ / name, [&](const fs::path& tmp) {
        fs::copy_file(file, tmp, fs::copy_options::overwrite_existing);
      });
    }
    const fs::path origin_file = dem::input_origin_file(dir_ / name);
    const std::string origin = fs::absolute(file).lexically_normal().string() + "\n";
    if (read_file(origin_file) != origin) write_file_atomically(origin_file, origin);
    names_[file] = name;
    return "../../inputs/" + name;
  }

 private:
  fs::path dir_;
  std::map<fs::path, std::string> names_;
};

// An unfinished run whose outputs another version of thermodem wrote (foreign_outputs): failed
// at once, exit 2, its folder as it was (`why` also appended to its run.log).
void refuse_to_resume(RunRecord& r, const fs::path& folder, const std::string& why) {
  r.status = "failed";
  r.exit_code = kExitBadInput;
  r.message = why + "; not resumed. Continue the sweep with the version of thermodem that started it, or give "
                    "--force to run it again from scratch";
  r.host = host_name();
  r.finished_utc = utc_now();
  std::ofstream(folder / "run.log", std::ios::app | std::ios::binary)
      << "=== " << r.finished_utc << " " << r.host << ": thermodem: error: " << r.message << "\n";
}

// Rank 0: the run folders made or checked, the finished runs kept; returns the runs to do.
// Throws std::invalid_argument (exit 2) for a folder that holds other scenarios than this
// sweep's, unless `force`. An unfinished run whose outputs another version wrote is failed
// (refuse_to_resume), unless `force`: then it runs again from scratch.
std::deque<std::size_t> prepare(const dem::Sweep& sweep, const SweepOptions& o, SweepLedger& ledger, std::size_t& kept,
                                std::size_t& from_checkpoint) {
  const fs::path& dir = ledger.dir;
  fs::create_directories(dir / "runs");
  // What an interrupted write of a sweep before this one left (the lock says none is running).
  for (const fs::path& folder : {dir, dir / "inputs", dir / "samples"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
      if (e.path().filename().string().find(".tmp-") != std::string::npos) fs::remove(e.path(), ec);
  }
  write_file_atomically(dir / "sweep.yaml", "# the sweep file " + fs::absolute(sweep.file).string() +
                                                 " as last run into this folder\n" + read_file(sweep.file));
  Inputs inputs(dir);
  const fs::path base_dir = sweep.scenario_file.parent_path();
  std::vector<std::string> conflicts;
  std::vector<std::string> texts;
  for (const dem::SweepRun& r : sweep.runs) {
    std::string text = dem::relocate_input_files(
        r.scenario_text, sweep.scenario_file.string(), base_dir,
        [&](const std::string& key, const fs::path& file) { return inputs.relocate(key, file); });
    const fs::path folder = run_folder(dir, r.id);
    const std::string old = read_file(folder / "scenario.yaml");
    if (!old.empty() && old != text) {
      if (!o.force) conflicts.push_back(r.id);
      else fs::remove_all(folder);
    }
    texts.push_back(std::move(text));
  }
  if (!conflicts.empty()) {
    std::string list;
    for (std::size_t k = 0; k < conflicts.size() && k < 5; ++k) list += (k ? ", " : "") + conflicts[k];
    if (conflicts.size() > 5) list += ", ...";
    throw std::invalid_argument("--out " + dir.string() + ": " + std::to_string(conflicts.size()) +
                                " run folder(s) hold another scenario than this sweep gives them (" + list +
                                "): another sweep's runs, or the sweep file changed; use another folder, or "
                                "--force to run them again");
  }
  std::deque<std::size_t> todo;
  kept = from_checkpoint = 0;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const dem::SweepRun& r = sweep.runs[i];
    const fs::path folder = run_folder(dir, r.id);
    fs::create_directories(folder);
    if (read_file(folder / "scenario.yaml") != texts[i]) write_file_atomically(folder / "scenario.yaml", texts[i]);
    // The scenario as the run will read it: from its folder, the inputs beside.
    const dem::Scenario sc = dem::parse_scenario(texts[i], (folder / "scenario.yaml").string(), folder);
    const std::string hash = content_hash(texts[i]);
    ledger.records[i].id = r.id;
    ledger.records[i].scenario_hash = hash;
    if (std::optional<FinishedRun> f = finished_run(dir, r.id, hash)) {
      ledger.set(i, *f);
      ++kept;
      continue;
    }
    std::error_code ec;
    if (fs::is_empty(folder / "checkpoints", ec) || ec) {
      todo.push_back(i);
    } else if (const std::string why = foreign_outputs(folder, sc, true, true); why.empty()) {
      ++from_checkpoint;
      todo.push_back(i);
    } else if (o.force) {  // from scratch: without a checkpoint, start_run empties its folder
      fs::remove_all(folder / "checkpoints");
      todo.push_back(i);
    } else {
      refuse_to_resume(ledger.records[i], folder, why);
    }
  }
  // Folders of runs this sweep does not have: reported, left alone, not in the tables.
  std::vector<std::string> strangers;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    const std::string name = e.path().filename().string();
    if (std::none_of(sweep.runs.begin(), sweep.runs.end(), [&](const dem::SweepRun& r) { return r.id == name; }))
      strangers.push_back(name);
  }
  if (!strangers.empty())
    std::printf("sweep: %zu folder(s) in %s are not runs of this sweep (left alone, not in the tables), e.g. %s\n",
                strangers.size(), (dir / "runs").string().c_str(), strangers.front().c_str());
  return todo;
}

// The closing lines; returns the exit code (1 when a run failed). The rate is over the runs
// `ran` (those this invocation ran; not those kept from before) that did not resume.
int report(const SweepLedger& ledger, const std::deque<std::size_t>& ran, std::size_t kept, double wall_s, int slots) {
  std::size_t done = 0;
  std::vector<std::size_t> failed;
  double it_rate_sum = 0;
  std::size_t rated = 0;
  for (std::size_t i = 0; i < ledger.records.size(); ++i) {
    if (ledger.records[i].status == "done") ++done;
    if (ledger.records[i].status == "failed") failed.push_back(i);
  }
  for (std::size_t i : ran) {
    const ordered_json& s = ledger.summaries[i];
    if (s.is_object() && s.contains("iterations") && s["iterations"].is_number() && ledger.records[i].wall_s > 0 &&
        !ledger.records[i].resumed) {
      it_rate_sum += s["iterations"].get<double>() / ledger.records[i].wall_s;
      ++rated;
    }
  }
  std::printf("sweep: %zu runs, %zu done (%zu kept from before), %zu failed, in %s with %d run(s) at a time", ledger.records.size(),
              done, kept, failed.size(), duration_text(wall_s).c_str(), slots);
  if (rated)
    std::printf("; %.0f iterations/s per run on average (%zu runs not resumed)", it_rate_sum / static_cast<double>(rated),
                rated);
  std::printf("\nsweep: tables in %s (results.csv, results.h5, table.csv, timings.csv)\n", ledger.dir.string().c_str());
  if (failed.empty()) return kExitOk;
  std::fprintf(stderr, "thermodem: sweep: %zu run(s) failed:\n", failed.size());
  bool bad_input = false;  // exit 2: the same command fails it again until its message's cause is fixed
  for (std::size_t i : failed) {
    std::fprintf(stderr, "  %s: exit %d: %s (runs/%s/run.log)\n", ledger.records[i].id.c_str(), ledger.records[i].exit_code,
                 ledger.records[i].message.c_str(), ledger.records[i].id.c_str());
    bad_input = bad_input || ledger.records[i].exit_code == kExitBadInput;
  }
  std::fprintf(stderr, "thermodem: sweep: the same command runs the failed runs again%s\n",
               bad_input ? "; those that exited 2 fail again until what their message names is fixed" : "");
  return kExitFailed;
}

int run_sweep(const SweepOptions& o) {
  SweepComm comm;
  if (comm.parallel()) prctl(PR_SET_PDEATHSIG, SIGKILL);  // a rank dies with its launcher
  const SignalGuard signals;
  const int jobs = o.jobs > 0 ? o.jobs : comm.parallel() ? 1 : std::max(1, available_cpus() / o.threads);
  RunSettings settings;
  if (!o.out.empty()) settings.dir = fs::absolute(o.out);
  if (comm.parallel() && available_cpus() < jobs * o.threads)  // mpirun binds a rank to a core when ranks <= cores
    std::fprintf(stderr,
                 "thermodem: sweep: warning: rank %d may use %d CPU(s) (the launcher's binding) for %d run(s) of %d "
                 "thread(s) at a time; start it with mpirun --bind-to none\n",
                 comm.rank(), available_cpus(), jobs, o.threads);
  settings.threads = o.threads;
  settings.exact_threads = o.exact_threads;
  settings.checkpoint_seconds = o.checkpoint_seconds;
  if (!o.no_sample_cache && !settings.dir.empty()) settings.sample_cache = settings.dir / "samples";
  settings.rank = comm.rank();

  if (comm.rank() > 0) {
    // Wait for rank 0's check of the sweep and its folder: 0 go, else its exit code.
    const int go = comm.broadcast(0);
    if (go != 0) return go < 0 ? kExitOk : go;
    const bool finished = work(settings, jobs, comm);
    if (!finished) SignalGuard::reraise();
    return comm.broadcast(0);
  }

  const auto wall0 = Clock::now();
  std::optional<dem::Sweep> sweep;
  std::optional<FolderLock> lock;
  std::optional<SweepLedger> ledger;
  std::deque<std::size_t> todo;
  std::size_t kept = 0, from_checkpoint = 0;
  const int setup = guarded([&] {
    sweep = dem::read_sweep(o.file, o.sets);
    if (o.dry_run) return;
    create_run_folder(settings.dir);  // exit 2 naming --out when it cannot be made or written
    lock.emplace(settings.dir);
    ledger.emplace(SweepLedger{*sweep, settings.dir, std::vector<RunRecord>(sweep->runs.size()),
                          std::vector<ordered_json>(sweep->runs.size())});
    todo = prepare(*sweep, o, *ledger, kept, from_checkpoint);
    ledger->write_tables();
  });
  comm.broadcast(setup != kExitOk ? setup : o.dry_run ? -1 : 0);  // the other ranks: fail, nothing to do, go
  if (setup != kExitOk) return setup;
  if (o.dry_run) {
    std::printf("sweep %s: %zu runs of %s\n", o.file.c_str(), sweep->runs.size(), sweep->scenario_file.string().c_str());
    for (const dem::SweepRun& r : sweep->runs) {
      std::printf("  %s:", r.id.c_str());
      for (const std::string& a : r.assignments) std::printf(" %s", a.c_str());
      std::printf("\n");
    }
    return kExitOk;
  }
  const int slots = jobs * comm.size();
  std::printf("sweep %s: %zu runs into %s: %zu finished before (kept), %zu to run (%zu with checkpoints), %d at a "
              "time%s\n",
              o.file.c_str(), sweep->runs.size(), settings.dir.string().c_str(), kept, todo.size(), from_checkpoint, slots,
              comm.parallel() ? (" on " + std::to_string(comm.size()) + " MPI ranks").c_str() : "");
  std::fflush(stdout);
  SweepProgress progress(sweep->runs.size(), kept, slots);
  LocalRuns local(settings, jobs);
  int code = kExitOk;
  const bool finished = [&] {
    try {
      return coordinate(*ledger, todo, local, comm, progress);
    } catch (const std::exception& e) {
      local.stop_all();
      if (!comm.parallel()) throw;
      std::fprintf(stderr, "thermodem: sweep failed: %s\n", e.what());
      comm.abort(kExitFailed);
    }
  }();
  progress.clear();
  if (!finished) {
    local.stop_all();
    ledger->write_tables();
    std::size_t done = 0;
    for (const RunRecord& r : ledger->records) done += r.status == "done";
    std::fprintf(stderr, "thermodem: sweep interrupted (signal %d): %zu of %zu runs done; the same command continues it\n",
                 static_cast<int>(g_sweep_signal), done, ledger->records.size());
    for (int r = 1; r < comm.size(); ++r) comm.send(r, SweepTag::abort, "");
    SignalGuard::reraise();
  }
  code = report(*ledger, todo, kept, std::chrono::duration<double>(Clock::now() - wall0).count(), slots);
  return comm.broadcast(code);
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "sweep", "run a study: a base scenario, fixed overrides and the keys to vary (their Cartesian product), "
               "N runs at a time or under mpirun; resumable");
  auto o = std::make_shared<SweepOptions>();
  cmd->add_option("sweep", o->file, "sweep file (YAML: scenario, set, vary)")->required();
  cmd->add_option("--out", o->out, "output folder (runs/<id>/, results.csv, results.h5, table.csv, timings.csv)");
  cmd->add_option("--jobs", o->jobs,
                  "runs at a time (per MPI rank; default: the CPUs available / --threads-per-run, 1 under MPI)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads-per-run", o->threads, "threads of each run: at most N, as `run --threads` (default 1)")->check(CLI::Range(1, kMaxThreads));
  cmd->add_flag("--exact-threads", o->exact_threads,
                "each run on exactly --threads-per-run threads, as `run --exact-threads` (the results are the same)");
  cmd->add_option("--checkpoint-seconds", o->checkpoint_seconds,
                  "each run writes a checkpoint after every M seconds of wall time, to continue from after a kill "
                  "(default 60; 0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", o->sets,
                  "a fixed override after the sweep file's set: (KEY=VALUE, e.g. --set sample.build.elements=2000 "
                  "for a reduced study; the runs then have other scenarios: use another --out)");
  cmd->add_flag("--no-sample-cache", o->no_sample_cache,
                "every run packs and bonds its own sample; by default the runs share DIR/samples/ (`run "
                "--sample-cache`), where each distinct sample.build is built once (the results are the same bits)");
  cmd->add_flag("--force", o->force,
                "run again the run folders that hold another scenario than this sweep's, and from scratch the "
                "unfinished runs whose outputs another version of thermodem wrote");
  cmd->add_flag("--dry-run", o->dry_run, "check the sweep file and list its runs; run nothing");
  cmd->callback([&exit_code, o] {
    if (o->out.empty() && !o->dry_run) {
      std::fprintf(stderr, "thermodem: error: sweep: --out DIR is required\n");
      exit_code = kExitBadInput;
      return;
    }
    exit_code = kExitOk;
    const int rc = guarded([&] { exit_code = run_sweep(*o); });
    if (rc != kExitOk) exit_code = rc;
  });
}

}  // namespace thermodem
