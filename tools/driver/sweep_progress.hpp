// What a sweep shows while it runs: a line per run that ends (stdout) and the runs done/total,
// failures, running and the time left: a status line redrawn on a terminal (stderr), off a
// terminal a plain line after each run and every five minutes.
#pragma once

#include "driver/sweep_runs.hpp"

#include <chrono>
#include <string>

namespace thermodem {

// "42 s", "3.5 min", "2.1 h".
std::string duration_text(double seconds);

class SweepProgress {
 public:
  // `done_before`: the runs finished by earlier invocations; `slots`: runs at a time.
  SweepProgress(std::size_t total, std::size_t done_before, int slots);
  void finished(const RunRecord& r, std::size_t running);
  void tick(std::size_t running);  // redraws at most once a second
  void clear();                    // the status line, before other output

 private:
  using Clock = std::chrono::steady_clock;
  std::string status(std::size_t running) const;
  void draw(std::size_t running, bool now);

  std::size_t total_, done_, failed_ = 0, ended_now_ = 0;
  int slots_;
  bool tty_, drawn_ = false;
  double wall_sum_ = 0;  // of the runs ended in this invocation
  Clock::time_point start_, last_;
};

}  // namespace thermodem
