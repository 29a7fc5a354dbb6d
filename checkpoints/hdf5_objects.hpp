// The one way this project writes HDF5 objects, and reads a dataset's unit: the sample file,
// the checkpoint and the table files (timeseries.h5, history.h5, results.h5) all create their
// files, groups and datasets here, so they share one set of creation properties:
//   * the HDF5 1.8 object format (readable by HDF5 >= 1.8; checksummed metadata, attributes
//     over 64 KiB),
//   * no object timestamps (the same content gives the same bytes),
//   * links kept in the group's object header, up to 256 per group (covered by its metadata
//     checksum; not in a fractal heap whose blocks carry no checksum and hold unused bytes),
//   * contiguous datasets, no compression,
// and one unit attribute, `units` (FORMAT.md, "HDF5 files"). Include only from .cpp files of
// dem_checkpoints (hdf5 is a private dependency). Steps report as in hdf5_support.hpp:
// `r.check(ok, what)` throws unless `ok`, naming the step; `r.bad(what)` throws.
#pragma once

#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/hdf5_support.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace dem::hdf5 {

// A dataset's unit ("m", "Pa", "1", ...) as a string attribute, named as in the CF conventions
// and NeXus (`ds.attrs["units"]` in h5py, what netCDF tools and xarray read).
inline constexpr const char* kUnitsAttribute = "units";
// Accepted on reading as the unit too (older table files carry it); never written.
inline constexpr const char* kLegacyUnitAttribute = "unit";

// Links compact up to this many per group (see above).
inline constexpr unsigned kCompactLinks = 256;

// The reporter of a file's writing steps: a step that failed means the file could not be
// written (a full disk, a vanished folder), an error of the run, not of its input:
// AtomicWriteError "<file>: cannot write: <step> failed (HDF5: <reason>)" (exit 1).
struct WriteSteps {
  std::string file;
  void check(bool ok, const std::string& what) const {
    if (!ok) throw AtomicWriteError(file + ": cannot write: " + what + " failed" + hdf5_reason());
  }
};

// Creates (truncates) `file` with the project's properties.
template <class Reporter>
Hid create_file(const Reporter& r, const std::string& file) {
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  r.check(fapl.valid() && H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) >= 0,
          "file access properties");
  // The root group's timestamps and links are set here; the other groups' in create_group.
  Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  r.check(fcpl.valid() && H5Pset_obj_track_times(fcpl.get(), 0) >= 0 &&
              H5Pset_link_phase_change(fcpl.get(), kCompactLinks, 0) >= 0,
          "file creation properties");
  Hid f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  r.check(f.valid(), "creating " + file);
  return f;
}

// Flushes and closes a file create_file made.
template <class Reporter>
void close_file(const Reporter& r, Hid& f) {
  r.check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL) >= 0, "flushing");
  r.check(f.close() >= 0, "closing");
}

// Creates the group at absolute `path` of file `f`.
template <class Reporter>
Hid create_group(const Reporter& r, hid_t f, const std::string& path) {
  Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  r.check(gcpl.valid() && H5Pset_obj_track_times(gcpl.get(), 0) >= 0 &&
              H5Pset_link_phase_change(gcpl.get(), kCompactLinks, 0) >= 0,
          "group properties");
  Hid g(H5Gcreate2(f, path.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  r.check(g.valid(), "creating group " + path);
  return g;
}

// What one dataset holds: `bytes` bytes at `data` of `mem_type`, stored as `file_type` in a
// dataspace of `dims` (empty: a scalar).
struct DatasetData {
  hid_t file_type;
  hid_t mem_type;
  std::vector<hsize_t> dims;
  const void* data;
  std::size_t bytes;
};

// Whether a dataset carries a `checksum` attribute (uint64): FNV-1a 64 of its raw data as
// stored (FORMAT.md, checkpoints).
enum class Checksum { none, fnv1a };

// Creates the dataset `name` of group `g` and writes it, then its checksum (if asked) and its
// unit (if `unit` is not null). `path` is the dataset's path as shown in messages.
template <class Reporter>
void write_dataset(const Reporter& r, hid_t g, const std::string& path, const char* name, const DatasetData& d,
                   const char* unit, Checksum checksum) {
  Hid space(d.dims.empty() ? H5Screate(H5S_SCALAR)
                           : H5Screate_simple(static_cast<int>(d.dims.size()), d.dims.data(), nullptr),
            H5Sclose);
  r.check(space.valid(), "dataspace for " + path);
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  r.check(dcpl.valid() && H5Pset_obj_track_times(dcpl.get(), 0) >= 0, "dataset properties");
  Hid dset(H5Dcreate2(g, name, d.file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  r.check(dset.valid(), "creating dataset " + path);
  if (d.bytes > 0)
    r.check(H5Dwrite(dset.get(), d.mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.data) >= 0, "writing dataset " + path);
  if (checksum == Checksum::fnv1a) {
    const std::uint64_t sum = fnv1a(d.data, d.bytes);
    write_scalar_attribute(r, dset.get(), path + "/checksum", "checksum", H5T_STD_U64LE, H5T_NATIVE_UINT64, &sum);
  }
  if (unit) write_string_attribute(r, dset.get(), path + "/" + kUnitsAttribute, kUnitsAttribute, unit);
}

// Strings as fixed-length rows (string_type), as wide as the longest plus its terminator.
struct StringRows {
  std::size_t width = 1;
  std::vector<char> bytes;
};
inline StringRows string_rows(const std::vector<std::string>& rows) {
  StringRows out;
  for (const std::string& s : rows) out.width = std::max(out.width, s.size() + 1);
  out.bytes.assign(rows.size() * out.width, '\0');
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].copy(&out.bytes[k * out.width], out.width - 1);
  return out;
}

// The unit of dataset `d` (at `path`, as shown in messages): its `units` attribute, else the
// legacy `unit`; `found` tells whether either exists.
template <class Reporter>
std::string read_unit(const Reporter& r, hid_t d, const std::string& path, bool& found) {
  for (const char* name : {kUnitsAttribute, kLegacyUnitAttribute}) {
    const htri_t has = H5Aexists(d, name);
    if (has < 0) r.bad("cannot look up attribute " + path + "/" + name);
    if (has > 0) {
      found = true;
      return read_string_attribute(r, d, path + "/" + name, name, OneValue::any_shape);
    }
  }
  found = false;
  return {};
}

// Checks that dataset `d` (at `path`) has the unit `expected`; a dataset without a unit
// attribute passes unless `required`.
template <class Reporter>
void check_unit(const Reporter& r, hid_t d, const std::string& path, const char* expected, bool required) {
  bool found = false;
  const std::string unit = read_unit(r, d, path, found);
  if (!found) {
    if (required) r.bad("missing attribute " + path + "/" + kUnitsAttribute + " (incomplete file?)");
    return;
  }
  if (unit != expected) r.bad("dataset " + path + " has units \"" + unit + "\", expected \"" + expected + "\"");
}

}  // namespace dem::hdf5
