// The HDF5 encoding of a checkpoint, reading side (FORMAT.md, "Checkpoint"): a visitor of
// checkpoint_fields::visit that reads and checks each field's dataset.
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/checkpoint_fields.hpp"
#include "thermodem/checkpoints/hdf5_objects.hpp"

#include <cstdio>
#include <cstring>
#include <system_error>

namespace dem {

namespace {

namespace fs = std::filesystem;
namespace cf = checkpoint_fields;
using namespace hdf5;

class Reader {
 public:
  static constexpr bool reading = true;

  Reader(hid_t f, const fs::path& file, std::uintmax_t file_size)
      : f_(f), file_(file.string()), file_size_(file_size) {}

  [[noreturn]] void bad(const std::string& what) const {
    throw CheckpointError(file_ + ": " + what + hdf5_reason());
  }
  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    bad(path(name) + " " + what);
  }

  void group(const char* name) {
    group_path_ = std::string("/") + name;
    if (H5Lexists(f_, group_path_.c_str(), H5P_DEFAULT) <= 0)
      bad("missing group " + group_path_ + " (incomplete file?)");
  }

  void root_string(const char* name, std::string& s) const { s = string_attribute(f_, std::string("/") + name, name); }

  // Checks /format and /format_version; returns the version.
  std::uint32_t root_attributes() {
    const std::string format = string_attribute(f_, "/format", "format");
    if (format != kCheckpointFormat)
      bad("attribute /format is \"" + format + "\", expected \"" + kCheckpointFormat + "\" (not a checkpoint)");
    const Hid attr = open_attribute(f_, "/format_version", "format_version", H5T_INTEGER);
    std::uint32_t version = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_UINT32, &version) < 0) bad("cannot read attribute /format_version");
    if (version < kOldestReadableCheckpointVersion || version > kCheckpointFormatVersion)
      bad("checkpoint format version " + std::to_string(version) + " is not supported (this build reads versions " +
          std::to_string(kOldestReadableCheckpointVersion) + " to " + std::to_string(kCheckpointFormatVersion) + ")");
    version_ = version;
    return version;
  }
  // The file's format version (checkpoint_fields.hpp, holds_fields_of).
  std::uint32_t file_version() const { return version_; }

  template <class T>
  void scalar(const char* name, T& x, const char* unit) const {
    const std::string p = path(name);
    const Hid d = open(p, H5Type<T>::file(), H5Type<T>::name, false);
    read(d, p, H5Type<T>::mem(), &x, sizeof(T), unit);
  }

  void array(const char* name, double* out, std::size_t n, const char* unit) const {
    const std::string p = path(name);
    hsize_t rows = 0;
    const Hid d = open(p, H5T_IEEE_F64LE, "float64", true, &rows);
    if (rows != n) bad("dataset " + p + " must hold " + std::to_string(n) + " values, found " + std::to_string(rows));
    read(d, p, H5T_NATIVE_DOUBLE, out, n * sizeof(double), unit);
  }

  void string(const char* name, std::string& s) const {
    const std::string p = path(name);
    std::size_t width = 0;
    const Hid d = open_strings(p, false, nullptr, width);
    plausible(p, 1, width);
    std::vector<char> buf(width, '\0');
    const Hid type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid()) bad("cannot inspect dataset " + p);
    read(d, p, type.get(), buf.data(), buf.size(), nullptr);
    s.assign(buf.data(), strnlen(buf.data(), width));
  }

  template <class T>
  void column(const char* name, std::vector<T>& col, const char* unit, cf::Extent e) {
    const std::string p = path(name);
    hsize_t rows = 0;
    const Hid d = open(p, H5Type<T>::file(), H5Type<T>::name, true, &rows);
    sized(p, rows, e);
    plausible(p, rows, sizeof(T));
    col.resize(rows);
    read(d, p, H5Type<T>::mem(), col.data(), col.size() * sizeof(T), unit);
  }

  void column(const char* name, std::vector<std::string>& col, const char* unit, cf::Extent e) {
    const std::string p = path(name);
    hsize_t rows = 0;
    std::size_t width = 0;
    const Hid d = open_strings(p, true, &rows, width);
    sized(p, rows, e);
    plausible(p, rows, width);
    std::vector<char> buf(rows * width, '\0');
    const Hid type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid()) bad("cannot inspect dataset " + p);
    read(d, p, type.get(), buf.data(), buf.size(), unit);
    col.resize(rows);
    for (std::size_t k = 0; k < rows; ++k) col[k].assign(&buf[k * width], strnlen(&buf[k * width], width));
  }

 private:
  std::string path(const std::string& name) const { return group_path_ + "/" + name; }

  void sized(const std::string& p, hsize_t rows, cf::Extent e) {
    const std::string why = extents_.check(e, p, rows);
    if (!why.empty()) bad(why);
  }

  // Refuses, before allocating, a dataset larger than the whole file.
  void plausible(const std::string& p, hsize_t rows, std::size_t row_bytes) const {
    if (rows > file_size_ / row_bytes)
      bad("dataset " + p + " claims more data than the file holds (corrupt file?)");
  }

  Hid open_attribute(hid_t loc, const std::string& p, const char* name, H5T_class_t cls) const {
    return hdf5::open_attribute(*this, loc, p, name, cls, OneValue::scalar);
  }

  std::string string_attribute(hid_t loc, const std::string& p, const char* name) const {
    return read_string_attribute(*this, loc, p, name, OneValue::scalar);
  }

  // Opens a dataset and checks it is scalar (`simple` false) or 1-D; `rows` gets its length.
  Hid open_dataset(const std::string& p, bool simple, hsize_t* rows) const {
    if (H5Lexists(f_, p.c_str(), H5P_DEFAULT) <= 0) bad("missing dataset " + p + " (incomplete file?)");
    Hid d(H5Dopen2(f_, p.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid()) bad("cannot open dataset " + p);
    Hid space(H5Dget_space(d.get()), H5Sclose);
    if (!space.valid()) bad("cannot inspect dataset " + p);
    const H5S_class_t cls = H5Sget_simple_extent_type(space.get());
    if (!simple) {
      if (cls != H5S_SCALAR) bad("dataset " + p + " must be a scalar");
      return d;
    }
    if (cls != H5S_SIMPLE || H5Sget_simple_extent_ndims(space.get()) != 1)
      bad("dataset " + p + " must have one dimension");
    if (H5Sget_simple_extent_dims(space.get(), rows, nullptr) < 0) bad("cannot inspect dataset " + p);
    return d;
  }

  Hid open(const std::string& p, hid_t file_type, const char* type_name, bool simple, hsize_t* rows = nullptr) const {
    Hid d = open_dataset(p, simple, rows);
    Hid type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid() || H5Tequal(type.get(), file_type) <= 0)
      bad("dataset " + p + " has the wrong type (expected " + type_name + ", little-endian)");
    return d;
  }

  Hid open_strings(const std::string& p, bool simple, hsize_t* rows, std::size_t& width) const {
    Hid d = open_dataset(p, simple, rows);
    Hid type(H5Dget_type(d.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0)
      bad("dataset " + p + " has the wrong type (expected fixed-length strings)");
    width = H5Tget_size(type.get());
    if (width == 0) bad("cannot inspect dataset " + p);
    return d;
  }

  // Reads the whole dataset into `bytes` bytes at `out`, then checks its stored size, checksum
  // and units.
  void read(const Hid& d, const std::string& p, hid_t mem_type, void* out, std::size_t bytes,
            const char* unit) const {
    if (bytes > 0) {
      if (H5Dget_storage_size(d.get()) != bytes)
        bad("dataset " + p + " has " + std::to_string(H5Dget_storage_size(d.get())) + " bytes of data, expected " +
            std::to_string(bytes) + " (truncated or corrupt file?)");
      if (H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
        bad("cannot read dataset " + p + " (truncated or corrupt file?)");
    }
    const std::string sum_path = p + "/checksum";
    const Hid attr = open_attribute(d.get(), sum_path, "checksum", H5T_INTEGER);
    std::uint64_t stored = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_UINT64, &stored) < 0) bad("cannot read attribute " + sum_path);
    const std::uint64_t computed = cf::fnv1a(out, bytes);
    if (stored != computed) {
      char msg[96];
      std::snprintf(msg, sizeof msg, " (stored %016llx, computed %016llx)", static_cast<unsigned long long>(stored),
                    static_cast<unsigned long long>(computed));
      bad("dataset " + p + " fails its checksum" + msg + ": the file is corrupt");
    }
    if (unit) check_unit(*this, d.get(), p, unit, true);
  }

  hid_t f_;
  std::string file_;
  std::uintmax_t file_size_;
  std::uint32_t version_ = kCheckpointFormatVersion;
  cf::Extents extents_;
  std::string group_path_;
};

}  // namespace

Checkpoint read_checkpoint(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw CheckpointError(file.string() + ": checkpoint file not found");
  if (!fs::is_regular_file(file, ec)) throw CheckpointError(file.string() + ": not a regular file");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw CheckpointError(file.string() + ": cannot read its size: " + ec.message());
  const Hdf5Use hdf5_use;
  if (H5Fis_hdf5(file.string().c_str()) <= 0)
    throw CheckpointError(file.string() + ": not an HDF5 file" + hdf5_reason());
  Hid f(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid())
    throw CheckpointError(file.string() + ": cannot open the HDF5 file (truncated or corrupt?)" + hdf5_reason());
  Checkpoint c;
  try {
    Reader r(f.get(), file, size);
    c.format_version = r.root_attributes();
    cf::visit(r, c);
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {  // std::bad_alloc, std::length_error
    throw CheckpointError(file.string() + ": cannot read: " + e.what());
  }
  if (f.close() < 0) throw CheckpointError(file.string() + ": error closing the file" + hdf5_reason());
  const std::string why = cf::find_inconsistency(c);
  if (!why.empty()) throw CheckpointError(file.string() + ": " + why);
  return c;
}

}  // namespace dem
