// A run folder holds one run (DESIGN §6): DIR/run.json names it (its run id, scenario and
// command), every checkpoint in DIR/checkpoints carries the same id, and while a thermodem
// process runs in it, it holds a lock on the folder.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace thermodem {

// A fresh run id: 16 hexadecimal digits, from the random device, the time and the process id.
std::string new_run_id();

// The files and folders of `dir` that belong to a run (run.json, summary.json, timings.json,
// timeseries.*, history.*, breaks.csv, checkpoints/, snapshots/ (and the snapshots*.pvd an older
// version wrote beside it), plots/, the
// .partial and .tmp-<pid> files of an unfinished one), by name; empty when there are none.
std::vector<std::string> run_files_in(const std::filesystem::path& dir);
// Removes them (--force); other files stay.
void clear_run_files(const std::filesystem::path& dir);

// DIR/run.json, when it exists and reads as JSON with a run_id; std::nullopt otherwise.
std::optional<nlohmann::json> read_run_record(const std::filesystem::path& dir);
// Writes DIR/run.json atomically.
void write_run_record(const std::filesystem::path& dir, const nlohmann::json& record);

// How a front end spells the output folder and the force option in the messages below: the
// CLI's `--out` and `--force`, the Python module's keywords `out` and `force=True`.
struct FolderOptionNames {
  const char* out = "--out";
  const char* force = "--force";
};
inline constexpr FolderOptionNames kPythonFolderNames{"out", "force=True"};

// Creates the --out folder `dir` (and its parents) and checks that it can be written: a folder
// that cannot be made or written (a read-only file system, no permission) is bad input
// (std::invalid_argument naming --out and the system's reason: exit 2), found before the run.
void create_run_folder(const std::filesystem::path& dir, const FolderOptionNames& names = {});

// For a run about to write into `dir`: exit 2 (std::invalid_argument) naming what it found
// when `dir` holds another run's files, unless `force` (then they are removed first).
// `allowed_run_id`: the files of that run are not another run's (resume in place).
void claim_run_folder(const std::filesystem::path& dir, bool force, const std::string& allowed_run_id = {},
                      const FolderOptionNames& names = {});

// Holds an exclusive lock (flock) on `dir` while it lives; throws std::invalid_argument when
// another process holds it (a thermodem still running there).
class RunFolderLock {
 public:
  explicit RunFolderLock(const std::filesystem::path& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Removes the temporary files (<name>.tmp-<pid>) that a process no longer alive left in `dir`,
// DIR/checkpoints and DIR/snapshots (an interrupted atomic write). Returns how many.
std::size_t remove_dead_temporaries(const std::filesystem::path& dir);

}  // namespace thermodem
