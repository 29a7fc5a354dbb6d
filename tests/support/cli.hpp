// Runs the built thermodem binary from a test and captures its exit code and output.
#pragma once

#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace dem::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A fresh empty folder under the system temp dir, unique per test process and name.
inline std::filesystem::path scratch_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() /
           ("thermodem-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Runs the shell command COMMAND (already quoted) in folder `cwd`, without standard input; its
// output goes through <tag>.stdout and <tag>.stderr in `cwd`.
inline CliResult run_command(const std::string& command, const std::filesystem::path& cwd, const std::string& tag) {
  const auto out = cwd / (tag + ".stdout"), err = cwd / (tag + ".stderr");
  const std::string cmd = "cd '" + cwd.string() + "' && " + command + " >'" + out.string() + "' 2>'" +
                          err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Runs `thermodem ARGS` (ARGS already shell-quoted) in folder `cwd`.
inline CliResult run_cli(const std::string& args, const std::filesystem::path& cwd) {
  return run_command("'" THERMODEM_BINARY "' " + args, cwd, "cli");
}

// Starts `thermodem ARGS...` in folder `cwd` as a child process, without standard input, its
// output to <tag>.stdout and <tag>.stderr there; returns its pid (-1 when fork fails).
inline pid_t spawn_cli(std::vector<std::string> args, const std::filesystem::path& cwd, const std::string& tag) {
  args.insert(args.begin(), "thermodem");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = tag + ".stdout", err = tag + ".stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    if (::chdir(cwd.c_str()) != 0) ::_exit(127);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(THERMODEM_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace dem::testing
