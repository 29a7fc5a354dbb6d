// thermodem: the command-line driver of the DEM engine.
#include "cli/commands.hpp"

#include "thermodem/core/isa.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sys/prctl.h>
#include <unistd.h>

int main(int argc, char** argv) {
  // Line-buffered stdout: redirected to a file (a batch log), each line is there when printed,
  // so that the log of a killed run holds what it printed.
  std::setvbuf(stdout, nullptr, _IOLBF, BUFSIZ);
  // A run started by `thermodem sweep` (tools/driver/sweep_runs.cpp) dies with the sweep.
  if (const char* parent = std::getenv("THERMODEM_PARENT_PID")) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != static_cast<pid_t>(std::atol(parent))) return thermodem::kExitFailed;  // already gone
    ::unsetenv("THERMODEM_PARENT_PID");
  }
  CLI::App app{"thermodem: discrete-element thermo-mechanical damage of two-phase brittle materials", "thermodem"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("thermodem ") + THERMODEM_VERSION);
  int exit_code = thermodem::kExitOk;
  thermodem::add_run_command(app, exit_code);
  thermodem::add_pack_command(app, exit_code);
  thermodem::add_bench_command(app, exit_code);
  thermodem::add_bench_threads_command(app, exit_code);
  thermodem::add_bounds_command(app, exit_code);
  thermodem::add_calibrate_command(app, exit_code);
  thermodem::add_resume_command(app, exit_code);
  thermodem::add_inspect_command(app, exit_code);
  thermodem::add_replay_command(app, exit_code);
  thermodem::add_branch_command(app, exit_code);
#ifdef THERMODEM_HAVE_FMI  // built with the FMUs and their importer (THERMODEM_FMU)
  thermodem::add_cosim_command(app, exit_code);
#endif
  thermodem::add_export_command(app, exit_code);
  thermodem::add_sweep_command(app, exit_code);
  thermodem::add_keys_command(app, exit_code);
  thermodem::add_commands_command(app, exit_code);
  // A bad THERMODEM_ISA stops every command before it reads or packs anything.
  if (const int rc = thermodem::guarded([] { dem::chosen_isa(); }); rc != thermodem::kExitOk) return rc;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : thermodem::kExitBadInput;
  }
  return exit_code;
}
