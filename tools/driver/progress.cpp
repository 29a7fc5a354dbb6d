#include "driver/progress.hpp"

#include "driver/sweep_progress.hpp"  // duration_text

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace thermodem {

namespace {
double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

Progress::Progress(ProgressSettings s)
    : settings_(s), tty_(::isatty(STDERR_FILENO) == 1), start_(Clock::now()), last_draw_(start_), stage_start_(start_) {}

void Progress::stage(std::size_t k, std::size_t n, const std::string& kind, double later_iterations) {
  k_ = k;
  n_ = n;
  kind_ = kind;
  later_iterations_ = later_iterations;
  stage_start_ = Clock::now();
  stage_fraction0_ = kUnknown;
  rate_started_ = false;
  rate_ = 0;
}

void Progress::update(const Reading& r) {
  if (!settings_.enabled) return;
  const auto now = Clock::now();
  if (!rate_started_) {  // the stage's first reading: the origin of its rate and its time left
    rate_started_ = true;
    rate_iteration_ = r.iteration;
    rate_time_ = now;
    stage_fraction0_ = r.fraction;
    stage_start_ = now;
    return;  // nothing to tell the pace from yet
  }
  const double since = seconds(now - last_draw_);
  if (tty_ ? since < 0.25 : (settings_.every_s <= 0 || since < settings_.every_s)) return;
  const double dt = seconds(now - rate_time_);
  if (dt > 0 && r.iteration > rate_iteration_) rate_ = static_cast<double>(r.iteration - rate_iteration_) / dt;
  rate_iteration_ = r.iteration;
  rate_time_ = now;
  last_draw_ = now;
  emit(text(r, seconds(now - start_)));
}

std::string Progress::text(const Reading& r, double elapsed_s) {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf, "[stage %zu/%zu %s] ", k_ + 1, n_, kind_.c_str());
  s += buf;
  const bool known = std::isfinite(r.fraction);
  if (known) {
    std::snprintf(buf, sizeof buf, "%5.1f%%  ", 100.0 * r.fraction);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "%s  iteration %llu  %.0f it/s  T = %.2f K  broken %llu", r.part,
                static_cast<unsigned long long>(r.iteration), rate_, r.T_K, static_cast<unsigned long long>(r.broken));
  s += buf;
  if (!r.status.empty()) s += "  " + r.status;
  // The stage's time left from its pace since its first reading (a resumed stage: from where it
  // resumed); the run's adds the later stages' iterations at the current rate.
  const double done = known && std::isfinite(stage_fraction0_) ? r.fraction - stage_fraction0_ : 0;
  const double stage_s = seconds(Clock::now() - stage_start_);
  if (done > 0 && stage_s > 0) {
    const double left = stage_s * (1 - r.fraction) / done;
    s += "  stage left " + duration_text(left);
    if (std::isfinite(later_iterations_) && (later_iterations_ == 0 || rate_ > 0))
      s += "  run left " + duration_text(left + (later_iterations_ > 0 ? later_iterations_ / rate_ : 0));
  } else {
    s += "  stage left ?";
  }
  s += "  elapsed " + duration_text(elapsed_s);
  return s;
}

void Progress::note(const std::string& label, const std::string& status) {
  if (!settings_.enabled || !tty_) return;
  const auto now = Clock::now();
  if (seconds(now - last_draw_) < 0.25) return;
  last_draw_ = now;
  emit("[" + label + "] " + status + "  elapsed " + duration_text(seconds(now - start_)));
}

void Progress::emit(const std::string& line) {
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace thermodem
