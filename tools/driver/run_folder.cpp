#include "driver/run_folder.hpp"

#include "driver/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace thermodem {

namespace fs = std::filesystem;

std::string new_run_id() {
  std::random_device rd;
  std::uint64_t x = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  x ^= static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  x ^= static_cast<std::uint64_t>(::getpid()) << 17;
  x = std::mt19937_64(x)();  // mix
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

namespace {

// A run's own file or folder names (the suffixes of unfinished writes aside).
bool is_run_file(const std::string& name) {
  static const char* const kNames[] = {"run.json",       "summary.json",  "timings.json", "timeseries.csv",
                                       "timeseries.h5",  "history.csv",   "history.h5",   "breaks.csv",
                                       "checkpoints",    "snapshots",     "snapshots.pvd", "plots"};
  for (const char* n : kNames)
    if (name == n) return true;
  // The other ParaView collections (snapshots.hpp): snapshots_by_iteration.pvd, snapshots_leg<k>.pvd.
  if (name.rfind("snapshots_", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".pvd") == 0) return true;
  if (name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0) return is_run_file(name.substr(0, name.size() - 8));
  const auto tmp = name.find(".tmp-");
  return tmp != std::string::npos && tmp > 0 && is_run_file(name.substr(0, tmp));
}

}  // namespace

std::vector<std::string> run_files_in(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_run_file(name)) found.push_back(name);
  }
  std::sort(found.begin(), found.end());
  return found;
}

void clear_run_files(const fs::path& dir) {
  for (const std::string& name : run_files_in(dir)) {
    std::error_code ec;
    fs::remove_all(dir / name, ec);
    if (ec) throw std::runtime_error("cannot remove " + (dir / name).string() + ": " + ec.message());
  }
}

std::optional<nlohmann::json> read_run_record(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return std::nullopt;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.is_object() && j.contains("run_id") && j["run_id"].is_string()) return j;
  } catch (const nlohmann::json::exception&) {
  }
  return std::nullopt;
}

void write_run_record(const fs::path& dir, const nlohmann::json& record) {
  write_file_atomically(dir / "run.json", record.dump(2) + "\n");
}

void claim_run_folder(const fs::path& dir, bool force, const std::string& allowed_run_id,
                      const FolderOptionNames& names) {
  const std::vector<std::string> found = run_files_in(dir);
  if (found.empty()) return;
  const auto record = read_run_record(dir);
  if (!allowed_run_id.empty() && record && (*record)["run_id"] == allowed_run_id) return;
  if (force) {
    clear_run_files(dir);
    return;
  }
  std::string what;
  for (std::size_t k = 0; k < found.size() && k < 8; ++k) what += (k ? ", " : "") + found[k];
  if (found.size() > 8) what += ", ... (" + std::to_string(found.size()) + " in all)";
  std::string whose = record ? " of run " + (*record)["run_id"].get<std::string>() +
                                   (record->contains("scenario") ? " (scenario " + (*record)["scenario"].dump() + ")" : "")
                             : "";
  throw std::invalid_argument(std::string(names.out) + " " + dir.string() + " holds another run's files" + whose + ": " +
                              what + "; a run folder holds one run: choose another " + names.out + ", or give " +
                              names.force + " to clear them");
}

void create_run_folder(const fs::path& dir, const FolderOptionNames& names) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::invalid_argument(names.out + (" " + dir.string()) + ": cannot create the folder: " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw std::invalid_argument(names.out + (" " + dir.string()) + ": cannot write into the folder: " +
                                std::strerror(errno));
}

RunFolderLock::RunFolderLock(const fs::path& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("cannot open " + dir.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw std::invalid_argument(dir.string() + " is in use: another thermodem process is running in it");
    throw std::runtime_error("cannot lock " + dir.string() + ": " + std::strerror(err));
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

std::size_t remove_dead_temporaries(const fs::path& dir) {
  std::size_t removed = 0;
  for (const fs::path& folder : {dir, dir / "checkpoints", dir / "snapshots"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string name = e.path().filename().string();
      const auto at = name.rfind(".tmp-");
      if (at == std::string::npos) continue;
      const std::string digits = name.substr(at + 5);
      if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      const auto pid = static_cast<pid_t>(std::stol(digits));
      if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;  // its writer may still be at it
      std::error_code rm;
      if (fs::remove(e.path(), rm)) ++removed;
    }
  }
  return removed;
}

}  // namespace thermodem
