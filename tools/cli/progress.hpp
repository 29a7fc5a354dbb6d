// A one-line progress display on a terminal (stderr); silent when stderr is not a terminal.
#pragma once

#include <chrono>
#include <string>

namespace thermodem {

class Progress {
 public:
  Progress();
  // Redraws at most every 0.25 s: the stage, its iteration count and a free-form status.
  void update(const std::string& stage, std::uint64_t iteration, const std::string& status);
  // Ends the line (if one was drawn).
  void finish();

 private:
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_, start_;
  std::uint64_t last_iteration_ = 0;
  double rate_ = 0;
};

}  // namespace thermodem
