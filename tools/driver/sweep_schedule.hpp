// How a sweep's runs are run: LocalRuns, the run processes of one rank; SweepLedger, rank 0's
// record of every run and the tables made of it; coordinate() on rank 0, which hands the runs
// out to its own slots and, under MPI, to the other ranks' as they become free, and work() on
// the other ranks.
#pragma once

#include "driver/sweep_comm.hpp"
#include "driver/sweep_progress.hpp"
#include "driver/sweep_runs.hpp"
#include "thermodem/scenario/sweep.hpp"

#include <nlohmann/json.hpp>

#include <csignal>
#include <deque>
#include <filesystem>
#include <utility>
#include <vector>

namespace thermodem {

// The signal that asks the sweep to stop (SIGINT, SIGTERM, SIGHUP; sweep_command.cpp), else 0.
extern volatile std::sig_atomic_t g_sweep_signal;

// Up to `jobs` run processes of this rank.
class LocalRuns {
 public:
  LocalRuns(const RunSettings& s, int jobs) : settings_(s), jobs_(jobs) {}
  bool free_slot() const { return static_cast<int>(running_.size() + failed_to_start_.size()) < jobs_; }
  std::size_t running() const { return running_.size(); }
  bool idle() const { return running_.empty() && failed_to_start_.empty(); }

  // Starts run `index` (start_run); a run that cannot start ends at once as failed.
  void start(std::size_t index, const std::string& id, bool fresh = false);
  // The runs that ended since the last call; a resume that found no checkpoint starts afresh.
  std::vector<std::pair<std::size_t, FinishedRun>> reap();
  // Stops every run (SIGTERM, SIGKILL after 10 s) and reaps them; they record nothing.
  void stop_all();

 private:
  RunSettings settings_;
  int jobs_;
  std::vector<RunProcess> running_;
  std::vector<std::pair<std::size_t, FinishedRun>> failed_to_start_;
};

// Rank 0's knowledge of every run: its record (an empty status: not finished) and summary.
struct SweepLedger {
  const dem::Sweep& sweep;
  std::filesystem::path dir;
  std::vector<RunRecord> records;
  std::vector<nlohmann::ordered_json> summaries;

  // Records how run `index` ended (a summary that does not parse makes it failed).
  void set(std::size_t index, const FinishedRun& f);
  void write_tables() const;  // sweep_tables.hpp
};

// Rank 0: runs `todo` (indices into the sweep's runs) on its own slots and the other ranks',
// records each end and rewrites the tables after each. Returns false when a signal stopped it
// (the other ranks then still run); true when every run ended (the other ranks told to stop).
bool coordinate(SweepLedger& ledger, std::deque<std::size_t> todo, LocalRuns& local, SweepComm& comm,
                SweepProgress& progress);

// Ranks > 0: asks rank 0 for runs, `jobs` at a time, runs them and sends each end back, until
// rank 0 says stop (true) or a signal stops it (false). Exits the process when rank 0 aborts.
bool work(const RunSettings& settings, int jobs, SweepComm& comm);

}  // namespace thermodem
