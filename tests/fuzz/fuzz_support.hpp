// Shared by the libFuzzer targets of tests/fuzz (docs/reliability.md, "Fuzzing").
//
// A target feeds one reader of outside bytes, catches the one error type that reader
// documents (the clean refusal: a message naming the file and what is wrong) and lets
// everything else escape: an uncaught exception, a sanitizer report, a timeout or an
// allocation beyond libFuzzer's -malloc_limit_mb is a crash, saved with its input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>

namespace thermodem::fuzz {

namespace fs = std::filesystem;

// The readers take paths: each input is written to this file first (in /dev/shm when the
// machine has it, so no disk is involved), one per process and target. Removed at exit.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) {
    const fs::path dir = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    path_ = dir / ("thermodem-fuzz-" + std::to_string(::getpid()) + "-" + name);
  }
  ~ScratchFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const fs::path& write(const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
      std::perror(path_.c_str());
      std::abort();  // the harness itself failed: not a finding
    }
    return path_;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The source tree (scenarios/ resolves relative paths of fuzzed scenarios).
inline fs::path source_dir() { return THERMODEM_SOURCE_DIR; }

}  // namespace thermodem::fuzz
