// What a run shows while it runs, on stderr: the stage k/n and its kind, the stage's fraction
// done, iterations per second, the time left for the stage (and for the run where the later
// stages' iteration counts are known), T and the broken bonds. On a terminal one line redrawn
// at most every 0.25 s; off a terminal (a batch log) the same as a plain line every
// `every_s` seconds (0: never). Disabled (--quiet): nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>

namespace thermodem {

struct ProgressSettings {
  bool enabled = true;
  double every_s = 10;  // off a terminal: a line every so many seconds; 0: none
};

class Progress {
 public:
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  explicit Progress(ProgressSettings s = {});

  // Stage `k` (0-based) of `n`, of kind `kind`, starts or resumes; `later_iterations`: the
  // iterations the stages after it will take (kUnknown when some stage's count is not known).
  void stage(std::size_t k, std::size_t n, const std::string& kind, double later_iterations);

  // After an iteration (a schedule stage: an advance) of the stage: `part` (the stage's phase,
  // e.g. "dilatometry_relax"), the engine's iteration, the stage's fraction done in [0, 1]
  // (kUnknown when not known), T [K], the broken bonds and a free-form status.
  struct Reading {
    const char* part = "";
    std::uint64_t iteration = 0;
    double fraction = kUnknown;
    double T_K = kUnknown;
    std::uint64_t broken = 0;
    std::string status;
  };
  void update(const Reading& r);

  // A step without a stage (packing the sample): its label and status, on a terminal only.
  void note(const std::string& label, const std::string& status);

  // Ends the line (if one was drawn on a terminal).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string text(const Reading& r, double now_s);
  void emit(const std::string& line);

  ProgressSettings settings_;
  bool tty_;
  bool drawn_ = false;
  Clock::time_point start_, last_draw_, stage_start_;
  std::size_t k_ = 0, n_ = 0;
  std::string kind_;
  double later_iterations_ = kUnknown;
  double stage_fraction0_ = kUnknown;  // the fraction at the first reading of the stage
  std::uint64_t rate_iteration_ = 0;   // the iteration and time the rate is measured from
  Clock::time_point rate_time_;
  bool rate_started_ = false;
  double rate_ = 0;                    // iterations per second
};

}  // namespace thermodem
