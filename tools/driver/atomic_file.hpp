// Output files that never leave a half-written file in place of a good one, streamed: the
// project's one atomic write (checkpoints/atomic_write.hpp: temporary file, fsync checked,
// rename, folder synced) behind an std::ostream.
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
  // Flushes, closes, fsyncs and renames onto the target, then fsyncs the folder. Throws
  // std::runtime_error (dem::AtomicWriteError) naming the target and the step on failure.
  void commit();

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `text` to `target` atomically (dem::write_atomically).
void write_file_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace thermodem
