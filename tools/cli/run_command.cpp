// `thermodem run [SCENARIO] [--out DIR] [--threads N] [--sample-cache DIR]`.
#include "cli/commands.hpp"
#include "cli/run_options.hpp"

namespace thermodem {

CLI::Option* add_threads_option(CLI::App& cmd, int& threads, const std::string& when_absent) {
  return cmd.add_option("--threads", threads, "engine threads: at most N, as many as measure fastest (fewer where other processes hold the "
                        "cores; 1: one thread), 0: up to all the CPUs (default: " + when_absent + ")")
      ->check(CLI::Range(0, kMaxThreads));
}

void add_thread_options(CLI::App& cmd, ThreadArgs& a, const std::string& when_absent) {
  add_threads_option(cmd, a.threads, when_absent);
  cmd.add_flag("--exact-threads", a.exact,
               "run on exactly --threads N threads (N >= 1), not as many as measure fastest: for checks and "
               "benchmarks of one team size; the results are the same")
      ->needs("--threads");
}

void ThreadArgs::apply(RunOptions& opt) const {
  if (exact && threads < 1)
    throw std::invalid_argument("--exact-threads needs --threads N with N >= 1, got --threads " + std::to_string(threads));
  opt.threads = threads;
  opt.exact_threads = exact;
}

void add_checkpoint_options(CLI::App& cmd, CheckpointOptions& ck) {
  cmd.add_option("--checkpoint-every", ck.every_iterations,
                 "a checkpoint <iteration>.h5 at the start of each stage and at the first iteration boundary (a "
                 "schedule stage: advance boundary) after every N iterations")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--checkpoint-seconds", ck.every_seconds,
                 "the same, after every M seconds of wall time")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--keep", ck.keep, "numbered checkpoints kept (the newest K; default 3)")->check(CLI::PositiveNumber);
  cmd.add_option("--checkpoint-at", ck.at_master_times_s,
                 "schedule stages (the only ones with master time): a checkpoint t<time>.h5 at the first advance "
                 "boundary at or after each of these master times [s] (kept)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
}

void OutputArgs::apply(RunOptions& opt) const {
  opt.quiet = quiet;
  opt.progress.enabled = !quiet;
  opt.progress.every_s = progress_every_s;
}

void add_output_options(CLI::App& cmd, OutputArgs& a) {
  cmd.add_flag("--quiet", a.quiet, "print nothing but errors: no progress, no per-stage lines");
  cmd.add_option("--progress-every", a.progress_every_s,
                 "when stderr is not a terminal (a batch log): a progress line every SECONDS (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

RunOptions ContinueArgs::run_options() const {
  RunOptions opt;
  opt.out_dir = out;
  team.apply(opt);
  opt.force = force;
  opt.checkpoints = checkpoints;
  output.apply(opt);
  return opt;
}

void add_continue_options(CLI::App& cmd, ContinueArgs& a) {
  cmd.add_option("checkpoint", a.checkpoint,
                 "checkpoint file (DIR/checkpoints/<iteration>.h5), or a run folder DIR: its newest complete "
                 "checkpoint")
      ->required();
  cmd.add_option("--out", a.out, "output folder")->required();
  add_thread_options(cmd, a.team, "the checkpoint's setting");
  cmd.add_flag("--force", a.force, "clear another run's files from the --out folder first");
  add_checkpoint_options(cmd, a.checkpoints);
  add_output_options(cmd, a.output);
}

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "run a scenario (the bundled default when none is given)");
  auto scenario = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto team = std::make_shared<ThreadArgs>();
  cmd->add_option("scenario", *scenario, "scenario YAML file");
  cmd->add_option("--out", *out, "output folder (default: out/<scenario name>)");
  add_thread_options(*cmd, *team, "the scenario's, else all");
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--set", *sets, "override a scenario value, e.g. --set sample.build.elements=2000");
  auto force = std::make_shared<bool>(false);
  cmd->add_flag("--force", *force,
                "the --out folder may hold another run's files: they are removed first (a run folder holds one run)");
  auto ck = std::make_shared<CheckpointOptions>();
  add_checkpoint_options(*cmd, *ck);
  auto output = std::make_shared<OutputArgs>();
  add_output_options(*cmd, *output);
  auto sample_cache = std::make_shared<std::string>();
  cmd->add_option("--sample-cache", *sample_cache,
                  "a folder of built samples (created when missing): a sample.build read from it when this spec was "
                  "built before, else built and written to it; the results are the same bits either way (docs/runs.md, "
                  "\"Sample cache\")");
  cmd->callback([&exit_code, scenario, out, team, sets, ck, force, output, sample_cache] {
    exit_code = guarded([&] {
      const dem::Scenario sc = scenario_to_run(*scenario, *sets);
      RunOptions opt;
      opt.out_dir = out->empty() ? default_out_dir(sc) : std::filesystem::path(*out);
      team->apply(opt);
      opt.force = *force;
      opt.checkpoints = *ck;
      output->apply(opt);
      opt.sample_cache = *sample_cache;
      run_scenario(sc, opt);
    });
  });
}

}  // namespace thermodem
