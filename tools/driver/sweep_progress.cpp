#include "driver/sweep_progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace thermodem {

std::string duration_text(double s) {
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

SweepProgress::SweepProgress(std::size_t total, std::size_t done_before, int slots)
    : total_(total), done_(done_before), slots_(std::max(slots, 1)), tty_(::isatty(STDERR_FILENO) == 1),
      start_(Clock::now()), last_(start_) {}

void SweepProgress::finished(const RunRecord& r, std::size_t running) {
  (r.status == "done" ? done_ : failed_) += 1;
  ++ended_now_;
  wall_sum_ += r.wall_s;
  clear();
  const std::string why = r.status == "done" ? "" : ": exit " + std::to_string(r.exit_code) + ": " + r.message;
  std::printf("sweep: [%zu/%zu] %s %s in %s%s%s\n", done_ + failed_, total_, r.id.c_str(),
              r.status == "done" ? "done" : "FAILED", duration_text(r.wall_s).c_str(), r.resumed ? " (resumed)" : "",
              why.c_str());
  if (!tty_) std::printf("sweep: %s\n", status(running).c_str());
  std::fflush(stdout);
  draw(running, true);
}

void SweepProgress::tick(std::size_t running) { draw(running, false); }

void SweepProgress::clear() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

std::string SweepProgress::status(std::size_t running) const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const std::size_t pending = total_ - done_ - failed_ - running;
  std::string left = "time left unknown";
  if (ended_now_ > 0) {  // the mean run time so far, over the slots; a running run half done
    const double mean = wall_sum_ / static_cast<double>(ended_now_);
    left = "about " +
           duration_text(mean * (static_cast<double>(pending) + 0.5 * static_cast<double>(running)) / slots_) + " left";
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%zu/%zu runs done, %zu failed, %zu running, %s elapsed, %s", done_, total_, failed_,
                running, duration_text(elapsed).c_str(), left.c_str());
  return buf;
}

void SweepProgress::draw(std::size_t running, bool now) {
  const auto t = Clock::now();
  const double since = std::chrono::duration<double>(t - last_).count();
  if (tty_) {
    if (!now && since < 1.0) return;
    std::fprintf(stderr, "\r\033[Ksweep: %s", status(running).c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else if (!now && since >= 300) {
    std::printf("sweep: %s\n", status(running).c_str());
    std::fflush(stdout);
  } else if (!now) {
    return;
  }
  last_ = t;
}

}  // namespace thermodem
