#include "driver/run_stream.hpp"

#include "thermodem/checkpoints/atomic_write.hpp"

#include "thermodem/checkpoints/table_file.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace thermodem {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

[[noreturn]] void fail(const std::string& what, const fs::path& file) {
  throw std::runtime_error(what + " " + file.string() + ": " + std::strerror(errno));
}

// Writes all n bytes to fd.
void write_all(int fd, const char* p, std::size_t n, const fs::path& file) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", file);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// The FNV-1a of the first n bytes of `file`; false when it is shorter or unreadable.
bool prefix_checksum(const fs::path& file, std::uint64_t n, std::uint64_t& sum) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  std::vector<char> buf(1 << 20);
  std::uint64_t h = dem::kFnvOffset, left = n;
  bool ok = true;
  while (left > 0) {
    const ssize_t r = ::read(fd, buf.data(), std::min<std::uint64_t>(left, buf.size()));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) {
      ok = false;
      break;
    }
    h = dem::fnv1a(buf.data(), static_cast<std::size_t>(r), h);
    left -= static_cast<std::uint64_t>(r);
  }
  ::close(fd);
  sum = h;
  return ok;
}

}  // namespace

RunStream::RunStream(fs::path target) : target_(std::move(target)), partial_(target_.string() + ".partial") {}

RunStream::~RunStream() {
  if (fd_ >= 0) {
    try {
      write_out();
    } catch (const std::exception&) {  // a destructor does not throw; the partial file stays as far as it got
    }
    ::close(fd_);
  }
}

void RunStream::start() {
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create", partial_);
  pos_ = {};
  buffer_.clear();
}

bool RunStream::restore(const fs::path& from_dir, const dem::StreamPosition& p, std::string& why) {
  const fs::path name = target_.filename();
  std::error_code ec;
  const bool here = fs::equivalent(from_dir, target_.parent_path(), ec);
  why.clear();
  for (const fs::path& candidate : {from_dir / (name.string() + ".partial"), from_dir / name}) {
    std::uint64_t sum = 0;
    if (!fs::exists(candidate, ec)) continue;
    if (!prefix_checksum(candidate, p.bytes, sum)) {
      why += (why.empty() ? "" : "; ") + candidate.string() + " holds fewer than " + std::to_string(p.bytes) + " bytes";
      continue;
    }
    if (sum != p.checksum) {
      why += (why.empty() ? "" : "; ") + candidate.string() + ": its first " + std::to_string(p.bytes) +
             " bytes are not the ones the checkpoint recorded";
      continue;
    }
    if (here) {  // keep the prefix of this folder's file
      if (candidate != partial_) {
        fs::rename(candidate, partial_, ec);
        if (ec) throw std::runtime_error("cannot rename " + candidate.string() + ": " + ec.message());
      }
      fd_ = ::open(partial_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd_ < 0) fail("cannot open", partial_);
      if (::ftruncate(fd_, static_cast<off_t>(p.bytes)) != 0) fail("cannot truncate", partial_);
      if (::lseek(fd_, 0, SEEK_END) < 0) fail("cannot seek in", partial_);
    } else {  // copy the prefix
      start();
      const int in = ::open(candidate.c_str(), O_RDONLY | O_CLOEXEC);
      if (in < 0) fail("cannot read", candidate);
      std::vector<char> buf(1 << 20);
      std::uint64_t left = p.bytes;
      while (left > 0) {
        const ssize_t r = ::read(in, buf.data(), std::min<std::uint64_t>(left, buf.size()));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) {
          ::close(in);
          fail("cannot read", candidate);
        }
        write_all(fd_, buf.data(), static_cast<std::size_t>(r), partial_);
        left -= static_cast<std::uint64_t>(r);
      }
      ::close(in);
    }
    pos_ = p;
    buffer_.clear();
    return true;
  }
  if (why.empty()) why = "no " + name.string() + ".partial or " + name.string() + " in " + from_dir.string();
  return false;
}

void RunStream::append(std::string_view text) {
  if (fd_ < 0) start();
  buffer_.append(text.data(), text.size());
  pos_.bytes += text.size();
  pos_.checksum = dem::fnv1a(text.data(), text.size(), pos_.checksum);
  if (buffer_.size() >= kBufferBytes) write_out();
}

void RunStream::write_out() {
  if (buffer_.empty()) return;
  write_all(fd_, buffer_.data(), buffer_.size(), partial_);
  buffer_.clear();
}

dem::StreamPosition RunStream::sync() {
  if (fd_ < 0) return pos_;
  write_out();
  if (::fsync(fd_) != 0) fail("cannot sync", partial_);
  return pos_;
}

void RunStream::commit() {
  if (fd_ < 0) return;
  sync();
  if (::close(fd_) != 0) {
    fd_ = -1;
    fail("cannot close", partial_);
  }
  fd_ = -1;
  dem::commit_temporary(partial_, target_, /*keep_on_failure=*/true);  // the one atomic rename (checkpoints/atomic_write)
}

void write_csv_as_hdf5(const fs::path& csv, const fs::path& h5, const std::string& group, const std::string& title,
                       const std::vector<CsvColumn>& columns) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  std::string expected;
  for (const CsvColumn& c : columns) expected += (expected.empty() ? "" : ",") + c.csv_name;
  std::string line;
  if (!std::getline(in, line) || line != expected)
    throw std::runtime_error(csv.string() + ": line 1 is not the header \"" + expected + "\"");
  std::vector<dem::TableColumn> numeric;
  std::vector<dem::TextColumn> text;
  std::vector<std::pair<bool, std::size_t>> where;  // text?, index
  for (const CsvColumn& c : columns) {
    if (c.text) {
      where.emplace_back(true, text.size());
      text.push_back({c.h5_name, {}});
    } else {
      where.emplace_back(false, numeric.size());
      numeric.push_back({c.h5_name, c.unit, {}});
    }
  }
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    std::size_t at = 0;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t end = c + 1 == columns.size() ? line.size() : line.find(',', at);
      if (end == std::string::npos)
        throw std::runtime_error(csv.string() + ": line " + std::to_string(n) + " has fewer than " +
                                 std::to_string(columns.size()) + " fields");
      const std::string field = line.substr(at, end - at);
      at = end + 1;
      if (where[c].first) {
        text[where[c].second].values.push_back(field);
        continue;
      }
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!field.empty()) {
        char* stop = nullptr;
        v = std::strtod(field.c_str(), &stop);
        if (stop != field.c_str() + field.size())
          throw std::runtime_error(csv.string() + ": line " + std::to_string(n) + ", column " + columns[c].csv_name +
                                   ": \"" + field + "\" is not a number");
      }
      numeric[where[c].second].values.push_back(v);
    }
  }
  dem::write_table_hdf5(h5, title, numeric, text, group);
}

}  // namespace thermodem
