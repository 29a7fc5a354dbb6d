// Runs the built thermodem binary from a test and captures its exit code and output.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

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

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace dem::testing
