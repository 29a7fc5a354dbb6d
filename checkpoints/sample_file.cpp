#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/hdf5_support.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <system_error>
#include <type_traits>
#include <vector>

namespace dem {

namespace {

namespace fs = std::filesystem;
using namespace hdf5;

constexpr const char* kFormatName = "thermodem-sample";

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw SampleFileError(file.string() + ": " + what);
}

// --- consistency, shared by write and read ------------------------------------------------

// `context` prefixes each message ("cannot write: " on write).
void validate(const SampleGeometry& s, const fs::path& file, const std::string& context) {
  const auto fail = [&](const fs::path& f, const std::string& what) {
    dem::fail(f, context + what);
  };
  const std::size_t n = s.position.size();
  if (n > std::numeric_limits<Index>::max())
    fail(file, "/elements/position has " + std::to_string(n) + " elements, more than uint32 ids allow");
  if (s.radius.size() != n)
    fail(file, "/elements/radius has " + std::to_string(s.radius.size()) +
                   " entries but /elements/position has " + std::to_string(n));
  if (s.phase.size() != n)
    fail(file, "/elements/phase has " + std::to_string(s.phase.size()) +
                   " entries but /elements/position has " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (!s.position[k].allFinite())
      fail(file, "/elements/position[" + std::to_string(k) + "] is not finite");
    if (!(std::isfinite(s.radius[k]) && s.radius[k] > 0))
      fail(file, "/elements/radius[" + std::to_string(k) + "] must be finite and > 0");
    const auto p = static_cast<unsigned>(s.phase[k]);
    if (p > static_cast<unsigned>(Phase::inclusion))
      fail(file, "/elements/phase[" + std::to_string(k) + "] = " + std::to_string(p) +
                     " is not a known phase (0 matrix, 1 inclusion)");
  }
  for (std::size_t k = 0; k < s.bonds.size(); ++k) {
    const BondPair& b = s.bonds[k];
    const std::string at = "/bonds/pairs[" + std::to_string(k) + "] = (" + std::to_string(b.i) +
                           ", " + std::to_string(b.j) + ")";
    if (!(b.i < b.j)) fail(file, at + " must have i < j");
    if (b.j >= n) fail(file, at + " refers to an element >= N = " + std::to_string(n));
    if (k > 0) {
      const BondPair& a = s.bonds[k - 1];
      if (!(a.i < b.i || (a.i == b.i && a.j < b.j)))
        fail(file, at + " is out of order or repeated: pairs must be sorted by (i, j), unique");
    }
  }
  for (int f = 0; f < kFaceCount; ++f) {
    const auto& ids = s.faces[static_cast<std::size_t>(f)];
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::string at = std::string("/faces/") + kFaceNames[f] + "[" + std::to_string(k) +
                             "] = " + std::to_string(ids[k]);
      if (ids[k] >= n) fail(file, at + " is not an element id < N = " + std::to_string(n));
      if (k > 0 && !(ids[k - 1] < ids[k]))
        fail(file, at + " is out of order or repeated: face ids must be sorted, unique");
    }
  }
  if (!s.box_min.allFinite() || !s.box_max.allFinite() || (s.box_min.array() > s.box_max.array()).any())
    fail(file, "/box/min and /box/max must be finite with min <= max");
}

// --- writing ------------------------------------------------------------------------------

class Writer {
 public:
  Writer(const fs::path& target, std::string omit) : target_(target), omit_(std::move(omit)) {}

  bool skip(const std::string& path) const {
    return !omit_.empty() && (path == omit_ || path.rfind(omit_ + "/", 0) == 0);
  }

  // A step that failed: the file could not be written (exit 1, as a full disk), not bad input.
  void check(bool ok, const std::string& what) const {
    if (!ok) throw AtomicWriteError(target_.string() + ": cannot write: " + what + " failed" + hdf5_reason());
  }

  void string_attribute(hid_t loc, const std::string& loc_path, const char* name,
                        const std::string& value) const {
    const std::string path = child(loc_path, name);
    if (!skip(path)) write_string_attribute(*this, loc, path, name, value);
  }

  template <class T>
  void scalar_attribute(hid_t loc, const std::string& loc_path, const char* name, T value) const {
    const std::string path = child(loc_path, name);
    if (!skip(path)) write_scalar_attribute(*this, loc, path, name, H5Type<T>::file(), H5Type<T>::mem(), &value);
  }

  // A group, or an invalid Hid when omitted.
  Hid group(hid_t file, const std::string& path) const {
    if (skip(path)) return Hid();
    Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    check(gcpl.valid() && H5Pset_obj_track_times(gcpl.get(), 0) >= 0, "group properties");
    Hid g(H5Gcreate2(file, path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
    check(g.valid(), "creating group " + path);
    return g;
  }

  template <class T>
  void dataset(const Hid& group, const std::string& group_path, const char* name,
               std::vector<hsize_t> dims, const T* data, bool metres) const {
    const std::string path = group_path + "/" + name;
    if (!group.valid() || skip(path)) return;
    Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    check(space.valid(), "dataspace for " + path);
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    check(dcpl.valid() && H5Pset_obj_track_times(dcpl.get(), 0) >= 0, "dataset properties");
    Hid dset(H5Dcreate2(group.get(), name, H5Type<T>::file(), space.get(), H5P_DEFAULT, dcpl.get(),
                        H5P_DEFAULT),
             H5Dclose);
    check(dset.valid(), "creating dataset " + path);
    hsize_t total = 1;
    for (hsize_t d : dims) total *= d;
    if (total > 0)
      check(H5Dwrite(dset.get(), H5Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0,
            "writing dataset " + path);
    if (metres) string_attribute(dset.get(), path, "units", "m");
  }

  void write(const SampleGeometry& s, const fs::path& file, int version) const {
    Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // The 1.8 object format: readable by HDF5 >= 1.8 and allows attributes > 64 KiB.
    check(fapl.valid() && H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) >= 0,
          "file access properties");
    // No timestamp on the root group either (groups and datasets get theirs switched off
    // where they are made): the same sample gives the same bytes.
    Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    check(fcpl.valid() && H5Pset_obj_track_times(fcpl.get(), 0) >= 0, "file creation properties");
    Hid f(H5Fcreate(file.string().c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
    check(f.valid(), "creating " + file.string());
    {
      const std::int32_t v = version;
      const std::uint64_t seed = s.seed;
      string_attribute(f.get(), "/", "format", kFormatName);
      scalar_attribute(f.get(), "/", "format_version", v);
      scalar_attribute(f.get(), "/", "seed", seed);
      string_attribute(f.get(), "/", "provenance", s.provenance);

      const hsize_t n = s.position.size();
      std::vector<double> xyz;
      xyz.reserve(3 * n);
      for (const Vec3& p : s.position) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
      std::vector<std::uint8_t> phase;
      phase.reserve(n);
      for (Phase p : s.phase) phase.push_back(static_cast<std::uint8_t>(p));
      {
        const Hid g = group(f.get(), "/elements");
        dataset(g, "/elements", "position", {n, 3}, xyz.data(), true);
        dataset(g, "/elements", "radius", {s.radius.size()}, s.radius.data(), true);
        dataset(g, "/elements", "phase", {phase.size()}, phase.data(), false);
      }
      {
        std::vector<std::uint32_t> pairs;
        pairs.reserve(2 * s.bonds.size());
        for (const BondPair& b : s.bonds) pairs.insert(pairs.end(), {b.i, b.j});
        const Hid g = group(f.get(), "/bonds");
        dataset(g, "/bonds", "pairs", {s.bonds.size(), 2}, pairs.data(), false);
      }
      {
        const Hid g = group(f.get(), "/faces");
        for (int k = 0; k < kFaceCount; ++k) {
          const auto& ids = s.faces[static_cast<std::size_t>(k)];
          dataset(g, "/faces", kFaceNames[k], {ids.size()}, ids.data(), false);
        }
      }
      {
        const Hid g = group(f.get(), "/box");
        const double lo[3] = {s.box_min.x(), s.box_min.y(), s.box_min.z()};
        const double hi[3] = {s.box_max.x(), s.box_max.y(), s.box_max.z()};
        dataset(g, "/box", "min", {3}, lo, true);
        dataset(g, "/box", "max", {3}, hi, true);
      }
    }
    check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL) >= 0, "flushing");
    check(f.close() >= 0, "closing");
  }

 private:
  // The path of attribute `name` of the object at `loc_path`.
  static std::string child(const std::string& loc_path, const char* name) {
    return (loc_path == "/" ? "/" : loc_path + "/") + name;
  }

  fs::path target_;
  std::string omit_;
};

// --- reading ------------------------------------------------------------------------------

class Reader {
 public:
  Reader(const fs::path& file, hid_t f) : file_(file), f_(f) {}

  [[noreturn]] void bad(const std::string& what) const { fail(file_, what + hdf5_reason()); }

  // Whether every component of an absolute path exists (H5Lexists needs the parents).
  bool exists(const std::string& path) const {
    std::size_t pos = 0;
    while ((pos = path.find('/', pos + 1)) != std::string::npos)
      if (H5Lexists(f_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
    return H5Lexists(f_, path.c_str(), H5P_DEFAULT) > 0;
  }

  std::string string_attribute(hid_t loc, const std::string& path, const char* name) const {
    return read_string_attribute(*this, loc, path, name, OneValue::any_shape);
  }

  template <class T>
  T integer_attribute(hid_t loc, const std::string& path, const char* name) const {
    const Hid attr = open_attribute(*this, loc, path, name, H5T_INTEGER, OneValue::any_shape);
    T value{};
    if (H5Aread(attr.get(), H5Type<T>::mem(), &value) < 0) bad("cannot read attribute " + path);
    return value;
  }

  // Reads a dataset of `rank` dimensions (the second, if any, must equal `width`) into a flat
  // vector; `rows` receives the first dimension.
  template <class T>
  std::vector<T> dataset(const std::string& path, int rank, hsize_t width, hsize_t& rows,
                         bool metres = false) const {
    constexpr H5T_class_t cls = std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
    if (!exists(path)) bad("missing dataset " + path + " (incomplete file?)");
    Hid dset(H5Dopen2(f_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.valid()) bad("cannot open dataset " + path);
    Hid type(H5Dget_type(dset.get()), H5Tclose);
    Hid space(H5Dget_space(dset.get()), H5Sclose);
    if (!type.valid() || !space.valid()) bad("cannot inspect dataset " + path);
    if (H5Tget_class(type.get()) != cls)
      bad("dataset " + path + " has the wrong type (expected " +
          (cls == H5T_FLOAT ? "floating point" : "integer") + ")");
    if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE ||
        H5Sget_simple_extent_ndims(space.get()) != rank)
      bad("dataset " + path + " must have " + std::to_string(rank) + " dimension(s)");
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
      bad("cannot inspect dataset " + path);
    if (rank == 2 && dims[1] != width)
      bad("dataset " + path + " must be N x " + std::to_string(width) + ", found " +
          std::to_string(dims[0]) + " x " + std::to_string(dims[1]));
    if (dims[0] > std::numeric_limits<Index>::max())
      bad("dataset " + path + " is too large (" + std::to_string(dims[0]) + " rows)");
    rows = dims[0];
    std::vector<T> out(static_cast<std::size_t>(rank == 2 ? dims[0] * width : dims[0]));
    if (!out.empty() &&
        H5Dread(dset.get(), H5Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      bad("cannot read dataset " + path + " (truncated or corrupt file?)");
    if (metres && H5Aexists(dset.get(), "units") > 0) {
      const std::string units = string_attribute(dset.get(), path + "/units", "units");
      if (units != "m") bad("dataset " + path + " has units \"" + units + "\", expected \"m\"");
    }
    return out;
  }

 private:
  const fs::path& file_;
  hid_t f_;
};

void write_file(const SampleGeometry& s, const fs::path& file, int version,
                const std::string& omit) {
  Writer(file, omit).write(s, file, version);
}

}  // namespace

void write_sample(const SampleGeometry& s, const fs::path& file) {
  validate(s, file, "cannot write: ");
  const Hdf5Use hdf5_use;
  write_atomically(file, [&](const fs::path& tmp) { Writer(file, {}).write(s, tmp, kSampleFormatVersion); });
}

SampleGeometry read_sample(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "sample file not found");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file");
  const Hdf5Use hdf5_use;
  const htri_t is_hdf5 = H5Fis_hdf5(file.string().c_str());
  if (is_hdf5 <= 0) fail(file, "not an HDF5 file" + hdf5_reason());
  Hid f(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) fail(file, "cannot open the HDF5 file (truncated or corrupt?)" + hdf5_reason());
  const Reader r(file, f.get());

  Hid root(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!root.valid()) r.bad("cannot open the root group");
  const std::string format = r.string_attribute(root.get(), "/format", "format");
  if (format != kFormatName)
    r.bad("attribute /format is \"" + format + "\", expected \"" + kFormatName + "\"");
  const int version =
      r.integer_attribute<std::int32_t>(root.get(), "/format_version", "format_version");
  if (version != kSampleFormatVersion)
    r.bad("sample format version " + std::to_string(version) + " is not supported (this build reads version " +
          std::to_string(kSampleFormatVersion) + ")");

  SampleGeometry s;
  s.seed = r.integer_attribute<std::uint64_t>(root.get(), "/seed", "seed");
  s.provenance = r.string_attribute(root.get(), "/provenance", "provenance");

  hsize_t n = 0, rows = 0;
  const auto xyz = r.dataset<double>("/elements/position", 2, 3, n, true);
  s.position.resize(n);
  for (std::size_t k = 0; k < n; ++k) s.position[k] = Vec3(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
  s.radius = r.dataset<double>("/elements/radius", 1, 0, rows, true);
  const auto phase = r.dataset<std::uint8_t>("/elements/phase", 1, 0, rows);
  s.phase.reserve(phase.size());
  for (std::uint8_t p : phase) s.phase.push_back(static_cast<Phase>(p));

  const auto pairs = r.dataset<std::uint32_t>("/bonds/pairs", 2, 2, rows);
  s.bonds.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) s.bonds[k] = BondPair{pairs[2 * k], pairs[2 * k + 1]};

  for (int k = 0; k < kFaceCount; ++k)
    s.faces[static_cast<std::size_t>(k)] = r.dataset<std::uint32_t>(
        std::string("/faces/") + kFaceNames[k], 1, 0, rows);

  for (const char* name : {"min", "max"}) {
    const std::string path = std::string("/box/") + name;
    const auto v = r.dataset<double>(path, 1, 0, rows, true);
    if (v.size() != 3) r.bad("dataset " + path + " must hold 3 values, found " + std::to_string(v.size()));
    (std::string(name) == "min" ? s.box_min : s.box_max) = Vec3(v[0], v[1], v[2]);
  }
  if (f.close() < 0) r.bad("error closing the file");

  validate(s, file, "");
  return s;
}

namespace detail {
void write_sample_for_test(const SampleGeometry& s, const fs::path& file, int format_version,
                           const std::string& omit_path) {
  const Hdf5Use hdf5_use;
  write_file(s, file, format_version, omit_path);
}
}  // namespace detail

}  // namespace dem
