// The thermodem subcommands; each returns the process exit code.
#pragma once

#include "driver/exit_codes.hpp"

#include <CLI/CLI.hpp>

namespace thermodem {

void add_run_command(CLI::App& app, int& exit_code);
void add_pack_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_bench_threads_command(CLI::App& app, int& exit_code);
void add_bounds_command(CLI::App& app, int& exit_code);
void add_calibrate_command(CLI::App& app, int& exit_code);
void add_resume_command(CLI::App& app, int& exit_code);
void add_inspect_command(CLI::App& app, int& exit_code);
void add_replay_command(CLI::App& app, int& exit_code);
void add_branch_command(CLI::App& app, int& exit_code);
void add_cosim_command(CLI::App& app, int& exit_code);
void add_export_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_keys_command(CLI::App& app, int& exit_code);
void add_commands_command(CLI::App& app, int& exit_code);

// Runs `body`, mapping exceptions to an exit code and a message on stderr.
int guarded(const std::function<void()>& body);

}  // namespace thermodem
