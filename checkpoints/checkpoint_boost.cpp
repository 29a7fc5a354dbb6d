// The in-memory encoding of a checkpoint (FORMAT.md, "Checkpoint state buffer"): a Boost
// binary archive of checkpoint_fields::visit between a magic tag, the format version and a
// length, and a trailing FNV-1a checksum.
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_fields.hpp"

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include <cstring>
#include <streambuf>
#include <string>
#include <type_traits>

namespace dem {

namespace {

namespace cf = checkpoint_fields;

constexpr char kMagic[8] = {'T', 'D', 'M', 'S', 'T', 'A', 'T', 'E'};
constexpr std::size_t kVersionAt = 8, kLengthAt = 12, kHeaderBytes = 20, kChecksumBytes = 8;

void put_le(std::byte* at, std::uint64_t value, int bytes) {
  for (int k = 0; k < bytes; ++k) at[k] = static_cast<std::byte>((value >> (8 * k)) & 0xff);
}
std::uint64_t get_le(const std::byte* at, int bytes) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(at[k]) << (8 * k);
  return v;
}

// Appends everything written to a byte vector.
class AppendBuffer : public std::streambuf {
 public:
  explicit AppendBuffer(std::vector<std::byte>& out) : out_(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const auto* b = reinterpret_cast<const std::byte*>(s);
    out_.insert(out_.end(), b, b + n);
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) out_.push_back(static_cast<std::byte>(c));
    return traits_type::not_eof(c);
  }

 private:
  std::vector<std::byte>& out_;
};

// Reads from a byte range without copying it.
class ReadBuffer : public std::streambuf {
 public:
  ReadBuffer(const std::byte* data, std::size_t size) {
    char* p = const_cast<char*>(reinterpret_cast<const char*>(data));  // never written through
    setg(p, p, p + size);
  }
  std::size_t consumed() const { return static_cast<std::size_t>(gptr() - eback()); }
  // Whether the n bytes `skip` bytes past the read position are all zero (false if fewer left).
  bool zeros_at(std::size_t skip, std::size_t n) const {
    if (static_cast<std::size_t>(egptr() - gptr()) < skip + n) return false;
    for (std::size_t k = 0; k < n; ++k)
      if (gptr()[skip + k] != 0) return false;
    return true;
  }
  // The 8-byte little-endian count at the read position (Boost's length of a string or size of
  // a vector, which it reads next) and the bytes after it; false when fewer than 8 are left.
  bool peek_count(std::uint64_t& count, std::size_t& left, std::size_t skip = 0) const {
    const auto available = static_cast<std::size_t>(egptr() - gptr());
    if (available < skip + 8) return false;
    count = get_le(reinterpret_cast<const std::byte*>(gptr()) + skip, 8);
    left = available - skip - 8;
    return true;
  }
};


// Adapts the field list to an archive: each field becomes `ar & field`.
template <class Archive>
class ArchiveVisitor {
 public:
  static constexpr bool reading = Archive::is_loading::value;

  // Reading: `source` is what the archive reads from, whose counts are checked (check_count).
  explicit ArchiveVisitor(Archive& ar, const ReadBuffer* source = nullptr) : ar_(ar), source_(source) {}

  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw CheckpointError(std::string(reading ? "buffer: " : "buffer: cannot write: ") + group_ + "/" + name +
                          " " + what);
  }

  void group(const char* name) { group_ = std::string("/") + name; }
  template <class S>
  void root_string(const char* name, S& s) {
    check_count(name, 1);
    ar_ & s;
  }
  template <class T>
  void scalar(const char*, T& x, const char*) {
    ar_ & x;
  }
  template <class P>
  void array(const char*, P* p, std::size_t n, const char*) {
    for (std::size_t k = 0; k < n; ++k) ar_ & p[k];
  }
  template <class S>
  void string(const char* name, S& s) {
    check_count(name, 1);
    ar_ & s;
  }
  template <class Vec>
  void column(const char* name, Vec& col, const char*, cf::Extent e) {
    if constexpr (std::is_same_v<typename Vec::value_type, std::string>)
      check_strings(name);
    else
      check_count(name, sizeof(typename Vec::value_type));
    ar_ & col;
    const std::string why = extents_.check(e, group_ + "/" + name, col.size());
    if (!why.empty()) throw CheckpointError(std::string(reading ? "buffer: " : "buffer: cannot write: ") + why);
  }

 private:
  // Before Boost reads a count and allocates for it (a string's length, a vector's size, then
  // resize: zeroed memory), the count is checked against the bytes left, each item taking at
  // least `item_bytes`: a damaged or crafted count behind a right checksum would otherwise
  // allocate up to exabytes (found by tests/fuzz/fuzz_state_buffer). Fewer than 8 bytes left:
  // Boost's own read fails.
  void check_count(const char* name, std::size_t item_bytes) const {
    if constexpr (reading) {
      std::uint64_t count = 0;
      std::size_t left = 0;
      if (source_ && source_->peek_count(count, left) && count > left / item_bytes)
        fail(name, "announces " + std::to_string(count) + " items, more than the " + std::to_string(left) +
                       " bytes left of the state can hold");
    }
  }

  // The one vector of strings (the materials' names), before Boost reads it: Boost's class
  // information (5 bytes, the first vector of strings of an archive), the count (8), the item
  // version (4), then each string's length (8) and text; every length must fit in what is
  // left (found by tests/fuzz/fuzz_state_buffer: a count of 2.6e13 strings). Should Boost's
  // layout differ, every good state would be refused here (the round-trip tests).
  void check_strings(const char* name) const {
    if constexpr (reading) {
      constexpr std::size_t kClassInfo = 5, kItemVersion = 4;
      std::uint64_t count = 0, length = 0;
      std::size_t left = 0, at = kClassInfo;
      if (!source_) return;
      // The class information as this build writes it (tracking level and class version 0):
      // other bytes would make Boost read another layout, unchecked.
      if (!source_->zeros_at(0, kClassInfo)) fail(name, "does not start with the class information of this format");
      if (!source_->peek_count(count, left, at)) return;
      if (count > left / 8) fail(name, "announces " + std::to_string(count) + " strings, more than the " +
                                           std::to_string(left) + " bytes left of the state can hold");
      at += 8 + kItemVersion;
      for (std::uint64_t k = 0; k < count; ++k) {
        if (!source_->peek_count(length, left, at) || length > left)
          fail(name, "string " + std::to_string(k) + " is longer than the bytes left of the state");
        at += 8 + length;
      }
    }
  }

  Archive& ar_;
  const ReadBuffer* source_;
  cf::Extents extents_;
  std::string group_;
};

}  // namespace

std::vector<std::byte> serialize_checkpoint(const Checkpoint& c) {
  std::vector<std::byte> out(kHeaderBytes);
  std::memcpy(out.data(), kMagic, sizeof kMagic);
  put_le(&out[kVersionAt], kCheckpointFormatVersion, 4);
  try {
    AppendBuffer sink(out);
    boost::archive::binary_oarchive ar(sink);
    ArchiveVisitor<boost::archive::binary_oarchive> v(ar);
    cf::visit(v, c);
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(std::string("buffer: cannot write: ") + e.what());
  }
  put_le(&out[kLengthAt], out.size() - kHeaderBytes, 8);
  const std::uint64_t sum = cf::fnv1a(out.data(), out.size());
  out.resize(out.size() + kChecksumBytes);
  put_le(&out[out.size() - kChecksumBytes], sum, 8);
  return out;
}

Checkpoint deserialize_checkpoint(const std::byte* data, std::size_t size) {
  const std::string n = std::to_string(size) + " bytes";
  if (size < sizeof kMagic || std::memcmp(data, kMagic, sizeof kMagic) != 0)
    throw CheckpointError("buffer: not a thermodem state (" + n + ", not starting with \"TDMSTATE\")");
  if (size < kHeaderBytes + kChecksumBytes)
    throw CheckpointError("buffer: truncated: " + n + ", less than the 28 of an empty state");
  const std::uint64_t version = get_le(data + kVersionAt, 4);
  if (version != kCheckpointFormatVersion)
    throw CheckpointError("buffer: state format version " + std::to_string(version) +
                          " is not supported (this build reads version " +
                          std::to_string(kCheckpointFormatVersion) + ")");
  const std::uint64_t length = get_le(data + kLengthAt, 8);
  const std::size_t payload = size - kHeaderBytes - kChecksumBytes;
  if (length != payload)
    throw CheckpointError("buffer: truncated or padded: " + n + " where its header announces " +
                          std::to_string(kHeaderBytes) + " + " + std::to_string(length) + " + " +
                          std::to_string(kChecksumBytes));
  const std::uint64_t stored = get_le(data + size - kChecksumBytes, 8);
  if (cf::fnv1a(data, size - kChecksumBytes) != stored)
    throw CheckpointError("buffer: checksum mismatch: the state is damaged");
  // The archive starts with Boost's signature, a string (8-byte length, then its text), which
  // Boost sizes a string for before it compares it: checked here first (found by
  // tests/fuzz/fuzz_state_buffer: a length of 2.6e14 behind a right checksum).
  static constexpr char kSignature[] = "serialization::archive";
  constexpr std::size_t kSignatureBytes = sizeof kSignature - 1;
  if (payload < 8 + kSignatureBytes || get_le(data + kHeaderBytes, 8) != kSignatureBytes ||
      std::memcmp(data + kHeaderBytes + 8, kSignature, kSignatureBytes) != 0)
    throw CheckpointError("buffer: the archive does not start with Boost's signature \"serialization::archive\"");
  Checkpoint c;
  ReadBuffer source(data + kHeaderBytes, payload);
  try {
    boost::archive::binary_iarchive ar(source);
    ArchiveVisitor<boost::archive::binary_iarchive> v(ar, &source);
    cf::visit(v, c);
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {  // boost::archive::archive_exception, std::bad_alloc
    throw CheckpointError(std::string("buffer: cannot parse the archive: ") + e.what());
  }
  if (source.consumed() != payload)
    throw CheckpointError("buffer: the archive ends after " + std::to_string(source.consumed()) + " of its " +
                          std::to_string(payload) + " bytes");
  const std::string why = cf::find_inconsistency(c);
  if (!why.empty()) throw CheckpointError("buffer: " + why);
  return c;
}

}  // namespace dem
