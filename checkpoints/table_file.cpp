#include "thermodem/checkpoints/table_file.hpp"

#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/hdf5_support.hpp"

#include <algorithm>
#include <stdexcept>
#include <unistd.h>

namespace dem {

namespace {

using hdf5::Hid;

struct Reporter {
  std::string file;
  void check(bool ok, const std::string& what) const {
    if (!ok) throw std::runtime_error(file + ": cannot write: " + what + hdf5::hdf5_reason());
  }
};

void write_file(const Reporter& r, const std::filesystem::path& path, const std::string& title,
                const std::vector<TableColumn>& columns, const std::vector<TextColumn>& text,
                const std::string& group) {
  // No object timestamps: the same table gives the same bytes.
  Hid fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  r.check(fcpl.valid() && dcpl.valid() && H5Pset_obj_track_times(fcpl.get(), 0) >= 0 &&
              H5Pset_obj_track_times(dcpl.get(), 0) >= 0,
          "creation properties");
  Hid f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose);
  r.check(f.valid(), "creating the file");
  Hid gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  r.check(gcpl.valid() && H5Pset_obj_track_times(gcpl.get(), 0) >= 0, "group properties");
  const std::string root = "/" + group;
  Hid g(H5Gcreate2(f.get(), group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  r.check(g.valid(), "creating " + root);
  hdf5::write_string_attribute(r, g.get(), root + "@title", "title", title);
  for (const TableColumn& c : columns) {
    const hsize_t n = c.values.size();
    Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    const std::string p = root + "/" + c.name;
    Hid d(H5Dcreate2(g.get(), c.name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
          H5Dclose);
    r.check(d.valid(), "creating " + p);
    if (n > 0) r.check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()) >= 0,
                       "writing " + p);
    hdf5::write_string_attribute(r, d.get(), p + "@unit", "unit", c.unit);
  }
  for (const TextColumn& c : text) {
    std::size_t width = 1;
    for (const std::string& s : c.values) width = std::max(width, s.size() + 1);
    std::vector<char> packed(c.values.size() * width, '\0');
    for (std::size_t k = 0; k < c.values.size(); ++k) c.values[k].copy(&packed[k * width], width - 1);
    const hsize_t n = c.values.size();
    Hid space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    const Hid type = hdf5::string_type(width);
    const std::string p = root + "/" + c.name;
    r.check(type.valid(), "string type for " + p);
    Hid d(H5Dcreate2(g.get(), c.name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
          H5Dclose);
    r.check(d.valid(), "creating " + p);
    if (n > 0) r.check(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()) >= 0, "writing " + p);
  }
  r.check(g.close() >= 0, "closing " + root);
  r.check(H5Fflush(f.get(), H5F_SCOPE_GLOBAL) >= 0, "flushing");
  r.check(f.close() >= 0, "closing");
}

}  // namespace

void write_table_hdf5(const std::filesystem::path& file, const std::string& title,
                      const std::vector<TableColumn>& columns, const std::vector<TextColumn>& text,
                      const std::string& group) {
  const hdf5::Hdf5Use hdf5_use;
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    write_file(Reporter{file.string()}, tmp, title, columns, text, group);
  });
}

}  // namespace dem
