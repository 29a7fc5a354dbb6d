#include "thermodem/checkpoints/atomic_write.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace dem {
namespace {

namespace fs = std::filesystem;

// Flushes a file or folder to the disk; 0, or the errno of the failure.
int sync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return errno;
  const int err = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return err;
}

[[noreturn]] void fail(const fs::path& target, const std::string& what, int err) {
  throw AtomicWriteError(target.string() + ": cannot write: " + what + " failed: " + std::strerror(err));
}

}  // namespace

fs::path temporary_path(const fs::path& target) {
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(static_cast<long long>(::getpid()));
  return tmp;
}

void commit_temporary(const fs::path& tmp, const fs::path& target, bool keep_on_failure) {
  std::error_code ignored;
  // Durable before the rename makes it visible under the final name.
  if (const int err = sync_path(tmp, O_RDONLY)) {
    if (!keep_on_failure) fs::remove(tmp, ignored);
    fail(target, "fsync of " + tmp.string(), err);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    if (!keep_on_failure) fs::remove(tmp, ignored);
    fail(target, "renaming " + tmp.string(), err);
  }
  fs::path folder = target.parent_path();
  if (folder.empty()) folder = ".";
  if (const int err = sync_path(folder, O_RDONLY | O_DIRECTORY); err != 0 && err != EINVAL)
    fail(target, "fsync of the folder " + folder.string() + " (the file is in place, its rename may not survive a "
                 "power cut)", err);
}

void write_atomically(const fs::path& target, const std::function<void(const fs::path& tmp)>& fill) {
  const fs::path tmp = temporary_path(target);
  try {
    fill(tmp);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  commit_temporary(tmp, target);
}

void write_atomically(const fs::path& target, const std::string& bytes) {
  write_atomically(target, [&](const fs::path& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(target, "creating " + tmp.string(), errno);
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int err = errno;
        ::close(fd);
        fail(target, "writing " + tmp.string(), err);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) fail(target, "closing " + tmp.string(), errno);
  });
}

}  // namespace dem
