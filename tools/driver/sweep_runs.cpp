#include "driver/sweep_runs.hpp"

#include "driver/atomic_file.hpp"
#include "thermodem/checkpoints/checkpoint_fields.hpp"

#include <algorithm>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace thermodem {

namespace fs = std::filesystem;
using nlohmann::json;

json to_json(const RunRecord& r) {
  return {{"id", r.id},
          {"status", r.status},
          {"exit_code", r.exit_code},
          {"message", r.message},
          {"scenario_hash", r.scenario_hash},
          {"summary_hash", r.summary_hash},
          {"wall_s", r.wall_s},
          {"resumed", r.resumed},
          {"host", r.host},
          {"rank", r.rank},
          {"threads", r.threads},
          {"finished_utc", r.finished_utc}};
}

RunRecord record_from_json(const json& j) {
  RunRecord r;
  r.id = j.at("id").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.exit_code = j.at("exit_code").get<int>();
  r.message = j.at("message").get<std::string>();
  r.scenario_hash = j.at("scenario_hash").get<std::string>();
  r.summary_hash = j.at("summary_hash").get<std::string>();
  r.wall_s = j.at("wall_s").get<double>();
  r.resumed = j.at("resumed").get<bool>();
  r.host = j.at("host").get<std::string>();
  r.rank = j.at("rank").get<int>();
  r.threads = j.at("threads").get<int>();
  r.finished_utc = j.at("finished_utc").get<std::string>();
  return r;
}

std::string content_hash(const std::string& bytes) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(dem::checkpoint_fields::fnv1a(bytes.data(), bytes.size())));
  return hex;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path run_folder(const fs::path& dir, const std::string& id) { return dir / "runs" / id; }

std::optional<FinishedRun> finished_run(const fs::path& dir, const std::string& id, const std::string& scenario_hash) {
  const fs::path folder = run_folder(dir, id);
  std::error_code ec;
  if (!fs::is_regular_file(folder / "sweep_run.json", ec)) return std::nullopt;
  try {
    FinishedRun f{record_from_json(json::parse(read_file(folder / "sweep_run.json"))), {}};
    if (f.record.status != "done" || f.record.scenario_hash != scenario_hash ||
        content_hash(read_file(folder / "scenario.yaml")) != scenario_hash)
      return std::nullopt;
    f.summary_text = read_file(folder / "summary.json");
    if (content_hash(f.summary_text) != f.record.summary_hash) return std::nullopt;
    return f;
  } catch (const json::exception&) {
    return std::nullopt;  // a record that does not parse: the run did not finish
  }
}

namespace {

// The running binary itself, even if its file was replaced since (a rebuild during a sweep):
// every run of a sweep runs the sweep's own code.
constexpr const char* kSelf = "/proc/self/exe";

// Removes everything in a run folder but its scenario and its log, for a start from scratch.
void empty_folder(const fs::path& folder) {
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name != "scenario.yaml" && name != "run.log") fs::remove_all(e.path());
  }
}

bool has_checkpoint(const fs::path& folder) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder / "checkpoints", ec))
    if (e.path().extension() == ".h5") return true;
  return false;
}

// The last line of this attempt's log that reports an error ("thermodem: ..."), else its last
// non-empty line.
std::string last_error_line(const fs::path& log, std::size_t offset) {
  const std::string text = read_file(log);
  std::istringstream in(offset < text.size() ? text.substr(offset) : std::string());
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (const auto cr = line.rfind('\r'); cr != std::string::npos) line = line.substr(cr + 1);  // progress redraws
    if (line.empty()) continue;
    last = line;
    if (line.rfind("thermodem: ", 0) == 0) error = line;
  }
  return error.empty() ? last : error;
}

}  // namespace

RunProcess start_run(const RunSettings& s, std::size_t index, const std::string& id, bool fresh) {
  const fs::path folder = run_folder(s.dir, id);
  std::error_code ec;
  fs::remove(folder / "sweep_run.json", ec);
  for (const auto& e : fs::directory_iterator(folder, ec))  // an interrupted write of the record
    if (e.path().filename().string().rfind("sweep_run.json.tmp-", 0) == 0) fs::remove(e.path(), ec);
  RunProcess p;
  p.index = index;
  p.id = id;
  p.resumed = !fresh && has_checkpoint(folder);
  if (!p.resumed) empty_folder(folder);

  std::vector<std::string> args{"thermodem"};
  if (p.resumed) {
    args.insert(args.end(), {"resume", folder.string(), "--out", folder.string()});
  } else {
    args.insert(args.end(), {"run", (folder / "scenario.yaml").string(), "--out", folder.string()});
    if (!s.sample_cache.empty()) args.insert(args.end(), {"--sample-cache", s.sample_cache.string()});
  }
  args.insert(args.end(), {"--threads", std::to_string(s.threads)});
  if (s.exact_threads) args.emplace_back("--exact-threads");
  if (s.checkpoint_seconds > 0)
    args.insert(args.end(), {"--checkpoint-seconds", std::to_string(s.checkpoint_seconds), "--keep", "2"});

  const fs::path log = folder / "run.log";
  {
    std::ofstream out(log, std::ios::app | std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + log.string());
    out << "=== " << utc_now() << " " << host_name() << " rank " << s.rank << ":";
    for (const std::string& a : args) out << ' ' << a;
    out << '\n';
  }
  p.log_offset = static_cast<std::size_t>(fs::file_size(log, ec));

  // The environment: ours, with the run's thread count and our pid (the run dies with us).
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0 && std::strncmp(*e, "THERMODEM_PARENT_PID=", 21) != 0)
      env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(s.threads));
  env.push_back("THERMODEM_PARENT_PID=" + std::to_string(::getpid()));
  std::vector<char*> argv, envp;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // The run gets default signal dispositions and an empty mask, whatever the sweep blocks.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setpgroup(&attr, 0);  // its own process group: a terminal's ^C reaches the sweep, which stops it
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  p.started = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&p.pid, kSelf, &actions, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start run " + id + ": " + std::strerror(rc));
  return p;
}

std::optional<FinishedRun> finish_run(const RunSettings& s, const RunProcess& p, int status) {
  const fs::path folder = run_folder(s.dir, p.id);
  FinishedRun f;
  RunRecord& r = f.record;
  r.id = p.id;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - p.started).count();
  r.resumed = p.resumed;
  r.host = host_name();
  r.rank = s.rank;
  r.threads = s.threads;
  r.finished_utc = utc_now();
  r.scenario_hash = content_hash(read_file(folder / "scenario.yaml"));
  std::error_code ec;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exit_code = 128 + WTERMSIG(status);
  } else {
    r.exit_code = 255;
  }
  if (p.resumed && r.exit_code == 2) return std::nullopt;  // no checkpoint it could continue from
  if (r.exit_code == 0 && fs::is_regular_file(folder / "summary.json", ec)) {
    r.status = "done";
    f.summary_text = read_file(folder / "summary.json");
    r.summary_hash = content_hash(f.summary_text);
  } else {
    r.status = "failed";
    if (WIFSIGNALED(status))
      r.message = std::string("ended by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
                  ")";
    else if (r.exit_code == 0)
      r.message = "exited 0 without writing summary.json";
    else
      r.message = last_error_line(folder / "run.log", p.log_offset);
  }
  write_file_atomically(folder / "sweep_run.json", to_json(r).dump(2) + "\n");
  return f;
}

}  // namespace thermodem
