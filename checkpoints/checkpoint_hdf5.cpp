// The HDF5 encoding of a checkpoint, writing side (FORMAT.md, "Checkpoint"): a visitor of
// checkpoint_fields::visit that turns each field into a dataset.
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_fields.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"
#include "thermodem/checkpoints/hdf5_objects.hpp"

#include <cstring>

namespace dem {

namespace {

namespace fs = std::filesystem;
namespace cf = checkpoint_fields;
using namespace hdf5;

class Writer {
 public:
  static constexpr bool reading = false;

  Writer(hid_t file, const fs::path& target, const detail::CheckpointDefects& defects)
      : file_(file), target_(target.string()), defects_(defects) {}

  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw CheckpointError(target_ + ": cannot write: " + path(name) + " " + what);
  }
  void check(bool ok, const std::string& what) const {
    if (!ok) throw CheckpointError(target_ + ": cannot write: " + what + " failed" + hdf5_reason());
  }

  void group(const char* name) {
    group_.close();
    group_path_ = std::string("/") + name;
    if (!skip(group_path_)) group_ = create_group(*this, file_, group_path_);
  }

  void root_string(const char* name, const std::string& value) const {
    if (!skip(std::string("/") + name)) string_attribute(file_, std::string("/") + name, name, value);
  }

  void root_attributes(std::uint32_t version) const {
    if (!skip("/format")) string_attribute(file_, "/format", "format", defects_.format);
    if (!skip("/format_version"))
      write_scalar_attribute(*this, file_, "/format_version", "format_version", H5T_STD_U32LE, H5T_NATIVE_UINT32,
                             &version);
  }

  template <class T>
  void scalar(const char* name, const T& x, const char* unit) {
    dataset(name, H5Type<T>::file(), H5Type<T>::mem(), false, 1, &x, sizeof(T), unit);
  }

  void array(const char* name, const double* p, std::size_t n, const char* unit) {
    dataset(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, true, n, p, n * sizeof(double), unit);
  }

  void string(const char* name, const std::string& s) {
    no_nul(name, s);
    const Hid t = string_type(s.size() + 1);
    check(t.valid(), "string type for " + path(name));
    dataset(name, t.get(), t.get(), false, 1, s.c_str(), s.size() + 1, nullptr);
  }

  template <class T>
  void column(const char* name, const std::vector<T>& col, const char* unit, cf::Extent e) {
    sized(name, col.size(), e);
    dataset(name, H5Type<T>::file(), H5Type<T>::mem(), true, col.size(), col.data(),
            col.size() * sizeof(T), unit);
  }

  // Strings as fixed-length rows, as wide as the longest plus its terminator.
  void column(const char* name, const std::vector<std::string>& col, const char* unit, cf::Extent e) {
    sized(name, col.size(), e);
    for (const std::string& s : col) no_nul(name, s);
    const StringRows rows = string_rows(col);
    const Hid t = string_type(rows.width);
    check(t.valid(), "string type for " + path(name));
    dataset(name, t.get(), t.get(), true, col.size(), rows.bytes.data(), rows.bytes.size(), unit);
  }

  void close() { group_.close(); }

 private:
  std::string path(const std::string& name) const { return group_path_ + "/" + name; }

  bool skip(const std::string& p) const {
    const std::string& omit = defects_.omit_path;
    return !omit.empty() && (p == omit || p.rfind(omit + "/", 0) == 0);
  }

  void sized(const char* name, std::size_t n, cf::Extent e) {
    const std::string why = extents_.check(e, path(name), n);
    if (!why.empty() && defects_.check_sizes) throw CheckpointError(target_ + ": cannot write: " + why);
  }

  void no_nul(const char* name, const std::string& s) const {
    if (s.find('\0') != std::string::npos) fail(name, "contains a NUL character, which HDF5 strings cannot hold");
  }

  void string_attribute(hid_t loc, const std::string& p, const char* name, const std::string& value) const {
    no_nul(name, value);
    write_string_attribute(*this, loc, p, name, value);
  }

  // A scalar (`simple` false) or 1-D dataset of n elements from `bytes` bytes at `data`, with
  // its checksum and units attributes.
  void dataset(const char* name, hid_t file_type, hid_t mem_type, bool simple, hsize_t n,
               const void* data, std::size_t bytes, const char* unit) const {
    const std::string p = path(name);
    if (!group_.valid() || skip(p)) return;
    write_dataset(*this, group_.get(), p, name,
                  {file_type, mem_type, simple ? std::vector<hsize_t>{n} : std::vector<hsize_t>{}, data, bytes}, unit,
                  Checksum::fnv1a);
  }

  hid_t file_;
  std::string target_;
  const detail::CheckpointDefects& defects_;
  cf::Extents extents_;
  std::string group_path_;
  Hid group_;
};

// Writes `c` to `file` (created or truncated); `shown` is the name used in messages.
void write_file(const Checkpoint& c, const fs::path& file, const fs::path& shown,
                const detail::CheckpointDefects& defects) {
  const WriteSteps steps{shown.string()};
  Hid f = create_file(steps, file.string());
  {
    Writer w(f.get(), shown, defects);
    w.root_attributes(defects.format_version);
    cf::visit(w, c);
    w.close();
  }
  close_file(steps, f);
}

}  // namespace

// A checkpoint that cannot be written (a full disk, a vanished folder) is an error of the run,
// not of its input: AtomicWriteError (exit 1), naming the file and the system's or HDF5's reason.
void write_checkpoint(const Checkpoint& c, const fs::path& file) {
  const Hdf5Use hdf5_use;
  write_atomically(file, [&](const fs::path& tmp) { write_file(c, tmp, file, detail::CheckpointDefects{}); });
}

namespace detail {
void write_checkpoint_for_test(const Checkpoint& c, const fs::path& file, const CheckpointDefects& defects) {
  const Hdf5Use hdf5_use;
  write_file(c, file, file, defects);
}
}  // namespace detail

}  // namespace dem
