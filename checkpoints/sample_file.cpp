#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/hdf5_objects.hpp"

#include <algorithm>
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

// --- the field list -----------------------------------------------------------------------

// Every field of a sample file after /format and /format_version (the header), in file order:
// the writer and the reader both walk it (FORMAT.md, "Sample file"). A visitor V provides
//   static constexpr bool reading;
//   attribute(name, T&)                    a root attribute; T: uint64, string
//   group(name)                            following datasets belong to /name
//   dataset(name, vector<T>& flat, width, unit)  N rows (width 0: a 1-D dataset of N, else
//                                          N x width) as row-major values; T: float64, uint8, uint32
//   values(name, double*, n, unit)         exactly n float64
// `unit` is nullptr where none applies.

// A vector of rows as one dataset of `width` columns (0: one column, a 1-D dataset): get(row,
// k) is a reference to column k of a row, stored as T.
template <class T, class V, class Rows, class Get>
void row_dataset(V& v, const char* name, Rows& rows, hsize_t width, const char* unit, Get get) {
  const std::size_t w = width == 0 ? 1 : static_cast<std::size_t>(width);
  std::vector<T> flat;
  if constexpr (!V::reading) {
    flat.reserve(rows.size() * w);
    for (const auto& row : rows)
      for (std::size_t k = 0; k < w; ++k) flat.push_back(static_cast<T>(get(row, k)));
  }
  v.dataset(name, flat, width, unit);
  if constexpr (V::reading) {
    rows.resize(flat.size() / w);
    for (std::size_t n = 0; n < rows.size(); ++n)
      for (std::size_t k = 0; k < w; ++k) {
        auto& field = get(rows[n], k);
        field = static_cast<std::remove_reference_t<decltype(field)>>(flat[n * w + k]);
      }
  }
}

template <class V, class S>
void visit_sample(V& v, S& s) {
  v.attribute("seed", s.seed);
  v.attribute("provenance", s.provenance);
  v.group("elements");
  row_dataset<double>(v, "position", s.position, 3, "m", [](auto& p, std::size_t k) -> auto& { return p.data()[k]; });
  row_dataset<double>(v, "radius", s.radius, 0, "m", [](auto& r, std::size_t) -> auto& { return r; });
  row_dataset<std::uint8_t>(v, "phase", s.phase, 0, nullptr, [](auto& p, std::size_t) -> auto& { return p; });
  v.group("bonds");
  row_dataset<std::uint32_t>(v, "pairs", s.bonds, 2, nullptr,
                             [](auto& b, std::size_t k) -> auto& { return k == 0 ? b.i : b.j; });
  v.group("faces");
  for (int k = 0; k < kFaceCount; ++k)
    row_dataset<std::uint32_t>(v, kFaceNames[k], s.faces[static_cast<std::size_t>(k)], 0, nullptr,
                               [](auto& id, std::size_t) -> auto& { return id; });
  v.group("box");
  v.values("min", s.box_min.data(), 3, "m");
  v.values("max", s.box_max.data(), 3, "m");
}

// The optional build counts, after the fields of visit_sample: both attributes, or neither.
constexpr const char* kCountNames[2] = {"delaunay_edges", "dropped_edges"};

// --- writing ------------------------------------------------------------------------------

class Writer {
 public:
  static constexpr bool reading = false;

  Writer(const fs::path& target, std::string omit) : steps_{target.string()}, omit_(std::move(omit)) {}

  // The file written from now on.
  void begin(hid_t f) { f_ = f; }

  void check(bool ok, const std::string& what) const { steps_.check(ok, what); }

  void header(int version) const {
    const std::int32_t v = version;
    if (!skip("/format")) write_string_attribute(*this, f_, "/format", "format", kFormatName);
    if (!skip("/format_version"))
      write_scalar_attribute(*this, f_, "/format_version", "format_version", H5Type<std::int32_t>::file(),
                             H5Type<std::int32_t>::mem(), &v);
  }

  void attribute(const char* name, const std::string& value) const {
    const std::string p = std::string("/") + name;
    if (!skip(p)) write_string_attribute(*this, f_, p, name, value);
  }
  void attribute(const char* name, const std::uint64_t& value) const {
    const std::string p = std::string("/") + name;
    if (!skip(p))
      write_scalar_attribute(*this, f_, p, name, H5Type<std::uint64_t>::file(), H5Type<std::uint64_t>::mem(), &value);
  }

  void group(const char* name) {
    group_.close();
    group_path_ = std::string("/") + name;
    if (!skip(group_path_)) group_ = create_group(*this, f_, group_path_);
  }

  template <class T>
  void dataset(const char* name, const std::vector<T>& flat, hsize_t width, const char* unit) const {
    std::vector<hsize_t> dims{width == 0 ? flat.size() : flat.size() / width};
    if (width != 0) dims.push_back(width);
    write(name, {H5Type<T>::file(), H5Type<T>::mem(), dims, flat.data(), flat.size() * sizeof(T)}, unit);
  }

  void values(const char* name, const double* p, hsize_t n, const char* unit) const {
    write(name, {H5Type<double>::file(), H5Type<double>::mem(), {n}, p, n * sizeof(double)}, unit);
  }

  void close() { group_.close(); }

 private:
  bool skip(const std::string& path) const {
    return !omit_.empty() && (path == omit_ || path.rfind(omit_ + "/", 0) == 0);
  }

  void write(const char* name, const DatasetData& d, const char* unit) const {
    const std::string p = group_path_ + "/" + name;
    if (group_.valid() && !skip(p)) write_dataset(*this, group_.get(), p, name, d, unit, Checksum::none);
  }

  WriteSteps steps_;
  hid_t f_ = -1;
  std::string omit_;
  std::string group_path_;
  Hid group_;
};

// Writes `s` to `file` (created or truncated) claiming `version`, without the object at `omit`;
// `target` is the name used in messages.
void write_file(const SampleGeometry& s, const fs::path& file, const fs::path& target, int version,
                const std::string& omit, const std::optional<SampleBuildCounts>& counts = std::nullopt) {
  Writer w(target, omit);
  Hid f = create_file(w, file.string());
  w.begin(f.get());
  w.header(version);
  visit_sample(w, s);
  w.close();
  if (counts) {
    w.attribute(kCountNames[0], counts->delaunay_edges);
    w.attribute(kCountNames[1], counts->dropped_edges);
  }
  close_file(w, f);
}

// --- reading ------------------------------------------------------------------------------

class Reader {
 public:
  static constexpr bool reading = true;

  Reader(const fs::path& file, hid_t f) : file_(file), f_(f) {}

  [[noreturn]] void bad(const std::string& what) const { fail(file_, what + hdf5_reason()); }

  // Checks /format and /format_version.
  void header() const {
    const std::string format = read_string_attribute(*this, f_, "/format", "format", OneValue::any_shape);
    if (format != kFormatName)
      bad("attribute /format is \"" + format + "\", expected \"" + kFormatName + "\"");
    std::int32_t version = 0;
    integer_attribute("format_version", version);
    if (version != kSampleFormatVersion)
      bad("sample format version " + std::to_string(version) + " is not supported (this build reads version " +
          std::to_string(kSampleFormatVersion) + ")");
  }

  void attribute(const char* name, std::string& value) const {
    value = read_string_attribute(*this, f_, std::string("/") + name, name, OneValue::any_shape);
  }
  void attribute(const char* name, std::uint64_t& value) const { integer_attribute(name, value); }

  // The build counts: nullopt when the file has neither attribute; both must be there otherwise.
  std::optional<SampleBuildCounts> counts() const {
    const bool a = H5Aexists(f_, kCountNames[0]) > 0, b = H5Aexists(f_, kCountNames[1]) > 0;
    if (!a && !b) return std::nullopt;
    if (!a || !b)
      bad(std::string("attribute /") + kCountNames[a ? 0 : 1] + " is there without /" + kCountNames[a ? 1 : 0]);
    SampleBuildCounts c;
    attribute(kCountNames[0], c.delaunay_edges);
    attribute(kCountNames[1], c.dropped_edges);
    return c;
  }

  void group(const char* name) { group_path_ = std::string("/") + name; }

  // A dataset of N rows (width 0: 1-D, else N x width) into `flat`.
  template <class T>
  void dataset(const char* name, std::vector<T>& flat, hsize_t width, const char* unit) const {
    const std::string path = group_path_ + "/" + name;
    hsize_t rows = 0;
    const Hid d = open<T>(path, width == 0 ? 1 : 2, width, rows);
    flat.resize(static_cast<std::size_t>(width == 0 ? rows : rows * width));
    read(d, path, flat, unit);
  }

  void values(const char* name, double* out, hsize_t n, const char* unit) const {
    const std::string path = group_path_ + "/" + name;
    hsize_t rows = 0;
    const Hid d = open<double>(path, 1, 0, rows);
    if (rows != n)
      bad("dataset " + path + " must hold " + std::to_string(n) + " values, found " + std::to_string(rows));
    std::vector<double> v(rows);
    read(d, path, v, unit);
    std::copy(v.begin(), v.end(), out);
  }

 private:
  template <class T>
  void integer_attribute(const char* name, T& value) const {
    const std::string path = std::string("/") + name;
    const Hid attr = open_attribute(*this, f_, path, name, H5T_INTEGER, OneValue::any_shape);
    if (H5Aread(attr.get(), H5Type<T>::mem(), &value) < 0) bad("cannot read attribute " + path);
  }

  // Whether every component of an absolute path exists (H5Lexists needs the parents).
  bool exists(const std::string& path) const {
    std::size_t pos = 0;
    while ((pos = path.find('/', pos + 1)) != std::string::npos)
      if (H5Lexists(f_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
    return H5Lexists(f_, path.c_str(), H5P_DEFAULT) > 0;
  }

  // Opens a dataset of `rank` dimensions (the second, if any, must equal `width`) whose type is
  // of T's class (floating point or integer: HDF5 converts within it); `rows` gets the first.
  template <class T>
  Hid open(const std::string& path, int rank, hsize_t width, hsize_t& rows) const {
    constexpr H5T_class_t cls = std::is_floating_point_v<T> ? H5T_FLOAT : H5T_INTEGER;
    if (!exists(path)) bad("missing dataset " + path + " (incomplete file?)");
    Hid dset(H5Dopen2(f_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dset.valid()) bad("cannot open dataset " + path);
    Hid type(H5Dget_type(dset.get()), H5Tclose);
    Hid space(H5Dget_space(dset.get()), H5Sclose);
    if (!type.valid() || !space.valid()) bad("cannot inspect dataset " + path);
    if (H5Tget_class(type.get()) != cls)
      bad("dataset " + path + " has the wrong type (expected " + (cls == H5T_FLOAT ? "floating point" : "integer") +
          ")");
    if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE || H5Sget_simple_extent_ndims(space.get()) != rank)
      bad("dataset " + path + " must have " + std::to_string(rank) + " dimension(s)");
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) bad("cannot inspect dataset " + path);
    if (rank == 2 && dims[1] != width)
      bad("dataset " + path + " must be N x " + std::to_string(width) + ", found " + std::to_string(dims[0]) + " x " +
          std::to_string(dims[1]));
    if (dims[0] > std::numeric_limits<Index>::max())
      bad("dataset " + path + " is too large (" + std::to_string(dims[0]) + " rows)");
    rows = dims[0];
    return dset;
  }

  // Reads all of `d` into `out` (sized to it), then checks its unit when it has one.
  template <class T>
  void read(const Hid& d, const std::string& path, std::vector<T>& out, const char* unit) const {
    if (!out.empty() && H5Dread(d.get(), H5Type<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      bad("cannot read dataset " + path + " (truncated or corrupt file?)");
    if (unit) check_unit(*this, d.get(), path, unit, false);
  }

  const fs::path& file_;
  hid_t f_;
  std::string group_path_;
};

}  // namespace

void write_sample(const SampleGeometry& s, const fs::path& file, const std::optional<SampleBuildCounts>& counts) {
  validate(s, file, "cannot write: ");
  const Hdf5Use hdf5_use;
  write_atomically(file, [&](const fs::path& tmp) { write_file(s, tmp, file, kSampleFormatVersion, {}, counts); });
}

SampleGeometry read_sample(const fs::path& file, std::optional<SampleBuildCounts>* counts) {
  std::error_code ec;
  if (!fs::exists(file, ec)) fail(file, "sample file not found");
  if (!fs::is_regular_file(file, ec)) fail(file, "not a regular file");
  const Hdf5Use hdf5_use;
  const htri_t is_hdf5 = H5Fis_hdf5(file.string().c_str());
  if (is_hdf5 <= 0) fail(file, "not an HDF5 file" + hdf5_reason());
  Hid f(H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) fail(file, "cannot open the HDF5 file (truncated or corrupt?)" + hdf5_reason());
  SampleGeometry s;
  {
    Reader r(file, f.get());
    r.header();
    visit_sample(r, s);
    if (counts) *counts = r.counts();
  }
  if (f.close() < 0) fail(file, "error closing the file" + hdf5_reason());
  validate(s, file, "");
  return s;
}

namespace detail {
void write_sample_for_test(const SampleGeometry& s, const fs::path& file, int format_version,
                           const std::string& omit_path) {
  const Hdf5Use hdf5_use;
  write_file(s, file, file, format_version, omit_path);
}
}  // namespace detail

}  // namespace dem
