#include "thermodem/checkpoints/table_file.hpp"

#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/hdf5_objects.hpp"

namespace dem {

namespace {

using hdf5::Hid;

void write_file(const hdf5::WriteSteps& r, const std::filesystem::path& path, const std::string& title,
                const std::vector<TableColumn>& columns, const std::vector<TextColumn>& text,
                const std::string& group) {
  Hid f = hdf5::create_file(r, path.string());
  const std::string root = "/" + group;
  Hid g = hdf5::create_group(r, f.get(), root);
  hdf5::write_string_attribute(r, g.get(), root + "/title", "title", title);
  for (const TableColumn& c : columns)
    hdf5::write_dataset(r, g.get(), root + "/" + c.name, c.name.c_str(),
                        {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {c.values.size()}, c.values.data(),
                         c.values.size() * sizeof(double)},
                        c.unit.c_str(), hdf5::Checksum::none);
  for (const TextColumn& c : text) {
    const hdf5::StringRows rows = hdf5::string_rows(c.values);
    const std::string p = root + "/" + c.name;
    const Hid type = hdf5::string_type(rows.width);
    r.check(type.valid(), "string type for " + p);
    hdf5::write_dataset(r, g.get(), p, c.name.c_str(),
                        {type.get(), type.get(), {c.values.size()}, rows.bytes.data(), rows.bytes.size()}, nullptr,
                        hdf5::Checksum::none);
  }
  r.check(g.close() >= 0, "closing " + root);
  hdf5::close_file(r, f);
}

}  // namespace

void write_table_hdf5(const std::filesystem::path& file, const std::string& title,
                      const std::vector<TableColumn>& columns, const std::vector<TextColumn>& text,
                      const std::string& group) {
  const hdf5::Hdf5Use hdf5_use;
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    write_file(hdf5::WriteSteps{file.string()}, tmp, title, columns, text, group);
  });
}

}  // namespace dem
