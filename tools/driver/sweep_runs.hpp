// One run of a sweep in its folder DIR/runs/<id>/: scenario.yaml (its exact scenario, which
// reruns alone with `thermodem run DIR/runs/<id>/scenario.yaml`), the run's own outputs
// (summary.json, timeseries.csv, checkpoints/, ...), run.log (its stdout and stderr, every
// attempt appended) and, written last, sweep_run.json: how it ended.
//
// A run is a child process of the same binary (`thermodem run`, or `thermodem resume` from its
// newest checkpoint), one per run: a crash, an abort or a leak of one run cannot take the sweep
// or the other runs with it, each run has its own OpenMP thread team and memory, and a run is
// exactly what `thermodem run` does with that scenario. It dies with the process that started
// it (THERMODEM_PARENT_PID, main.cpp), so a killed sweep leaves no run behind.
#pragma once

#include "driver/host_time.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <sys/types.h>

namespace thermodem {

struct RunRecord {
  std::string id;
  std::string status;         // "done" or "failed"; empty: not finished
  int exit_code = 0;          // the run process's; 128 + N when signal N ended it
  std::string message;        // failed: why (the run's last error line)
  std::string scenario_hash;  // content_hash() of its scenario.yaml
  std::string summary_hash;   // of its summary.json (done)
  double wall_s = 0;          // of the attempt that ended it, measured by the sweep
  bool resumed = false;       // that attempt continued from a checkpoint
  std::string host;
  int rank = 0;               // the MPI rank that ran it (0 without MPI)
  int threads = 1;
  std::string finished_utc;
};
nlohmann::json to_json(const RunRecord& r);
RunRecord record_from_json(const nlohmann::json& j);  // throws nlohmann::json::exception

// FNV-1a 64 of the bytes, as 16 hex digits.
std::string content_hash(const std::string& bytes);
std::string read_file(const std::filesystem::path& file);  // "" when missing

// What every run process of a sweep gets.
struct RunSettings {
  std::filesystem::path dir;       // the sweep folder (absolute)
  int threads = 1;                 // --threads of each run
  bool exact_threads = false;      // and --exact-threads
  double checkpoint_seconds = 60;  // --checkpoint-seconds of each run (0: none)
  std::filesystem::path sample_cache;  // --sample-cache of each fresh run (empty: none)
  int rank = 0;
};

std::filesystem::path run_folder(const std::filesystem::path& dir, const std::string& id);

// A finished run's record and summary text: sweep_run.json says done, its scenario.yaml hashes
// to `scenario_hash` and its summary.json to the recorded hash. nullopt otherwise.
struct FinishedRun {
  RunRecord record;
  std::string summary_text;
};
std::optional<FinishedRun> finished_run(const std::filesystem::path& dir, const std::string& id,
                                        const std::string& scenario_hash);

// A run process started by start_run().
struct RunProcess {
  std::size_t index = 0;
  std::string id;
  pid_t pid = -1;
  bool resumed = false;
  std::size_t log_offset = 0;  // where this attempt's lines start in run.log
  std::chrono::steady_clock::time_point started;
};

// Starts run `id`: `thermodem resume` from its folder when it holds a checkpoint (and `fresh`
// is false), else `thermodem run` of its scenario.yaml into its emptied folder (all but
// scenario.yaml and run.log removed). Throws std::runtime_error when the process cannot start.
RunProcess start_run(const RunSettings& settings, std::size_t index, const std::string& id, bool fresh = false);

// After the process ended with wait status `status`: writes sweep_run.json and returns the
// record and, when done, the summary text. nullopt when a resume found no checkpoint to
// continue from (exit code 2): then start_run(..., fresh = true).
std::optional<FinishedRun> finish_run(const RunSettings& settings, const RunProcess& p, int status);

}  // namespace thermodem
