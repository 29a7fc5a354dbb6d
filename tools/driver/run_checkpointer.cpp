#include "driver/run_checkpointer.hpp"

#include "driver/checkpoint_files.hpp"
#include "driver/host_time.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"

#include <algorithm>
#include <cstdio>

namespace thermodem {
namespace {

double seconds_since(RunClock::time_point t0) { return std::chrono::duration<double>(RunClock::now() - t0).count(); }

}  // namespace

namespace fs = std::filesystem;

Checkpointer::Checkpointer(Run& run, std::uint64_t iteration)
    : run_(run), last_write_(RunClock::now()), dir_(run.opt.out_dir / "checkpoints") {
  fs::create_directories(dir_);
  const std::uint64_t n = run.opt.checkpoints.every_iterations;
  if (n > 0) next_iteration_ = (iteration / n + 1) * n;
}

void Checkpointer::stage_start(std::size_t k, const dem::Engine& e, double master_time_s) {
  pending_times_.clear();
  for (double at : run_.opt.checkpoints.at_master_times_s)
    if (at > master_time_s) pending_times_.push_back(at);  // a resumed stage is past the others
  if (!enabled() && !(run_.opt.checkpoints.at_start && !started_)) return;
  started_ = true;
  numbered(k, e, nullptr, dem::StageState{});
}

void Checkpointer::stage_resumed(double master_time_s) {
  pending_times_.clear();
  for (double at : run_.opt.checkpoints.at_master_times_s)
    if (at > master_time_s) pending_times_.push_back(at);
}

void Checkpointer::after_step(std::size_t k, const dem::Engine& e, const dem::StepperState* st,
                              const dem::StageState& s, bool last) {
  const CheckpointOptions& o = run_.opt.checkpoints;
  if (!o.enabled()) return;
  const std::uint64_t it = e.iteration();
  bool due = false;
  if (o.every_iterations > 0 && it >= next_iteration_) due = true;
  if (o.every_seconds > 0 && seconds_since(last_write_) >= o.every_seconds) due = true;
  if (due && !last) numbered(k, e, st, s);
  if (s.kind == dem::StageKind::schedule)
    for (double& at : pending_times_)
      if (s.master_time_s >= at) {
        char name[48];
        std::snprintf(name, sizeof name, "t%.10g.h5", s.master_time_s);
        write(k, e, st, s, dir_ / name);
        at = std::numeric_limits<double>::infinity();  // written
      }
}

void Checkpointer::final(const dem::Engine& e) {
  write(run_.sc.stages.size(), e, nullptr, dem::StageState{}, dir_ / "final.h5");
}

std::pair<std::size_t, double> Checkpointer::take_counts() {
  const auto out = std::make_pair(written_, write_seconds_);
  written_ = 0;
  write_seconds_ = 0;
  return out;
}

void Checkpointer::numbered(std::size_t k, const dem::Engine& e, const dem::StepperState* st,
                            const dem::StageState& s) {
  write(k, e, st, s, dir_ / (std::to_string(e.iteration()) + ".h5"));
  const std::uint64_t n = run_.opt.checkpoints.every_iterations;
  if (n > 0) next_iteration_ = (e.iteration() / n + 1) * n;
  prune();
}

void Checkpointer::write(std::size_t k, const dem::Engine& e, const dem::StepperState* st, const dem::StageState& s,
                         const fs::path& file) {
  run_.guards.check_fatal(e);  // no checkpoint of a state that fails the guards
  const auto t0 = RunClock::now();
  dem::Checkpoint c = dem::make_checkpoint(e, st ? *st : run_.stepper, run_.sc.text, run_.sc.name);
  c.stage = s;
  c.run.stage_index = k;
  c.run.results = run_.results.dump();
  // The outputs on the disk as far as they go now, so that a resume continues exactly them.
  c.run.timeseries = run_.ts.stream().sync();
  c.run.history = run_.history.stream().sync();
  c.meta.created_utc = utc_now();
  c.meta.host = host_name();
  std::error_code ec;
  c.meta.run_directory = fs::absolute(run_.opt.out_dir, ec).string();
  c.meta.wall_seconds = seconds_since(run_.wall0);
  c.meta.scenario_directory = run_.opt.scenario_directory.string();
  c.meta.run_id = run_.run_id;
  dem::write_checkpoint(c, file);
  run_.guards.checkpoint_written(file);
  last_write_ = RunClock::now();
  write_seconds_ += std::chrono::duration<double>(last_write_ - t0).count();
  ++written_;
}

void Checkpointer::prune() {
  auto numbered = numbered_checkpoints(dir_);
  while (numbered.size() > std::max<std::size_t>(run_.opt.checkpoints.keep, 1)) {
    std::filesystem::remove(numbered.begin()->second);
    numbered.erase(numbered.begin());
  }
}

}  // namespace thermodem
