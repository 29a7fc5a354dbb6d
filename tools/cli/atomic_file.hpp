// Output files that never leave a half-written file in place of a good one: written to a
// temporary name in the same folder, flushed, then renamed over the target.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace thermodem {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // an uncommitted file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, closes and renames onto the target. Throws std::runtime_error on failure.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `text` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace thermodem
