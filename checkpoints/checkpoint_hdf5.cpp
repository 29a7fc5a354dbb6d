// The HDF5 encoding of a checkpoint, writing side (FORMAT.md, "Checkpoint"): a visitor of
// checkpoint_fields::visit that turns each field into a dataset.
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_fields.hpp"
#include "thermodem/checkpoints/checkpoint_testing.hpp"
#include "thermodem/checkpoints/hdf5_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace dem {

namespace {

namespace fs = std::filesystem;
namespace cf = checkpoint_fields;
using namespace hdf5;

// Links stored in the group's object header (covered by its metadata checksum), not in a
// fractal heap whose blocks carry no checksum and hold unused bytes.
constexpr unsigned kCompactLinks = 256;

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
    if (skip(group_path_)) return;
    Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    check(gcpl.valid() && H5Pset_obj_track_times(gcpl.get(), 0) >= 0 &&
              H5Pset_link_phase_change(gcpl.get(), kCompactLinks, 0) >= 0,
          "group properties");
    group_ = Hid(H5Gcreate2(file_, group_path_.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
    check(group_.valid(), "creating group " + group_path_);
  }

  void root_string(const char* name, const std::string& value) const {
    if (!skip(std::string("/") + name)) string_attribute(file_, std::string("/") + name, name, value);
  }

  void root_attributes(std::uint32_t version) const {
    if (!skip("/format")) string_attribute(file_, "/format", "format", defects_.format);
    if (!skip("/format_version"))
      scalar_attribute(file_, "/format_version", "format_version", H5T_STD_U32LE, H5T_NATIVE_UINT32, &version);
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
    std::size_t width = 1;
    for (const std::string& s : col) {
      no_nul(name, s);
      width = std::max(width, s.size() + 1);
    }
    std::vector<char> buf(col.size() * width, '\0');
    for (std::size_t k = 0; k < col.size(); ++k) std::memcpy(&buf[k * width], col[k].data(), col[k].size());
    const Hid t = string_type(width);
    check(t.valid(), "string type for " + path(name));
    dataset(name, t.get(), t.get(), true, col.size(), buf.data(), buf.size(), unit);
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

  void scalar_attribute(hid_t loc, const std::string& p, const char* name, hid_t file_type,
                        hid_t mem_type, const void* value) const {
    write_scalar_attribute(*this, loc, p, name, file_type, mem_type, value);
  }

  // A scalar (`simple` false) or 1-D dataset of n elements from `bytes` bytes at `data`, with
  // its checksum and units attributes.
  void dataset(const char* name, hid_t file_type, hid_t mem_type, bool simple, hsize_t n,
               const void* data, std::size_t bytes, const char* unit) const {
    const std::string p = path(name);
    if (!group_.valid() || skip(p)) return;
    Hid space(simple ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    check(space.valid(), "dataspace for " + p);
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(dcpl.valid() && H5Pset_obj_track_times(dcpl.get(), 0) >= 0, "dataset properties");
    Hid dset(H5Dcreate2(group_.get(), name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
             H5Dclose);
    check(dset.valid(), "creating dataset " + p);
    if (bytes > 0)
      check(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, "writing dataset " + p);
    const std::uint64_t sum = cf::fnv1a(data, bytes);
    scalar_attribute(dset.get(), p + "/checksum", "checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
    if (unit) string_attribute(dset.get(), p + "/units", "units", unit);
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
  // A step that failed: the file could not be written (exit 1, as a full disk), not bad input.
  const auto check = [&](bool ok, const std::string& what) {
    if (!ok) throw AtomicWriteError(shown.string() + ": cannot write: " + what + " failed" + hdf5_reason());
  };
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // The 1.8 object format: readable by HDF5 >= 1.8, with checksummed metadata.
  check(fapl.valid() && H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) >= 0,
        "file access properties");
  Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  check(fcpl.valid() && H5Pset_obj_track_times(fcpl.get(), 0) >= 0 &&
            H5Pset_link_phase_change(fcpl.get(), kCompactLinks, 0) >= 0,
        "file creation properties");
  Hid f(H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  check(f.valid(), "creating " + file.string());
  {
    Writer w(f.get(), shown, defects);
    w.root_attributes(defects.format_version);
    cf::visit(w, c);
    w.close();
  }
  check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL) >= 0, "flushing");
  check(f.close() >= 0, "closing");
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
