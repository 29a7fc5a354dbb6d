#include "driver/atomic_file.hpp"

#include "thermodem/checkpoints/atomic_write.hpp"

#include <stdexcept>
#include <system_error>

namespace thermodem {

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(dem::temporary_path(target_)) {
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(target_.string() + ": cannot write: creating " + temp_.string() + " failed");
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good) throw std::runtime_error(target_.string() + ": cannot write: writing " + temp_.string() + " failed");
  dem::commit_temporary(temp_, target_);  // fsync, rename, fsync of the folder (throws AtomicWriteError)
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, const std::string& text) {
  dem::write_atomically(target, text);
}

}  // namespace thermodem
