#include "cli/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace thermodem {

Progress::Progress() : tty_(::isatty(STDERR_FILENO) == 1), last_(std::chrono::steady_clock::now()), start_(last_) {}

void Progress::update(const std::string& stage, std::uint64_t iteration, const std::string& status) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  if (dt < 0.25) return;
  if (iteration > last_iteration_) rate_ = static_cast<double>(iteration - last_iteration_) / dt;
  last_ = now;
  last_iteration_ = iteration;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r\033[K[%s] iteration %llu  %s  %.0f it/s  %.0f s", stage.c_str(),
               static_cast<unsigned long long>(iteration), status.c_str(), rate_, elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace thermodem
