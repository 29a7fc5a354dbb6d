#include "thermodem/checkpoints/file_kind.hpp"

#include "thermodem/checkpoints/hdf5_objects.hpp"

#include <cstring>
#include <fstream>

namespace dem {
namespace {

namespace fs = std::filesystem;

constexpr unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
constexpr char kStateMagic[8] = {'T', 'D', 'M', 'S', 'T', 'A', 'T', 'E'};  // checkpoint_boost.cpp

// A string attribute `name` of the object at `path` in `f`, or "" when absent or not a string.
std::string string_attribute(hid_t f, const char* path, const char* name) {
  if (H5Aexists_by_name(f, path, name, H5P_DEFAULT) <= 0) return {};
  const hdf5::Hid a(H5Aopen_by_name(f, path, name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return {};
  const hdf5::Hid type(H5Aget_type(a.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return {};
  const std::size_t width = H5Tget_size(type.get());
  if (width == 0 || width > 4096) return {};
  std::string s(width, '\0');
  if (H5Aread(a.get(), type.get(), s.data()) < 0) return {};
  s.resize(std::strlen(s.c_str()));
  return s;
}

void identify_hdf5(const fs::path& file, FileIdentity& id) {
  const hdf5::Hdf5Use use;
  id.kind = FileKind::other_hdf5;
  const hdf5::Hid f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) {
    H5Eclear2(H5E_DEFAULT);
    id.opened = false;
    return;
  }
  id.format = string_attribute(f.get(), "/", "format");
  if (id.format == hdf5::kCheckpointFormat) id.kind = FileKind::checkpoint;
  else if (id.format == "thermodem-sample") id.kind = FileKind::sample;
  else if (id.format.empty())
    for (const char* g : {"timeseries", "history", "results"})
      if (H5Lexists(f.get(), g, H5P_DEFAULT) > 0) {
        const std::string path = std::string("/") + g;
        id.title = string_attribute(f.get(), path.c_str(), "title");
        if (!id.title.empty()) {
          id.kind = FileKind::table;
          id.group = g;
          H5G_info_t info{};
          const hdf5::Hid grp(H5Gopen2(f.get(), path.c_str(), H5P_DEFAULT), H5Gclose);
          if (grp.valid() && H5Gget_info(grp.get(), &info) >= 0)
            for (hsize_t k = 0; k < info.nlinks && k < 1000; ++k) {
              char name[256] = {};
              if (H5Lget_name_by_idx(grp.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) < 0)
                continue;
              std::string unit = string_attribute(grp.get(), name, hdf5::kUnitsAttribute);
              if (unit.empty()) unit = string_attribute(grp.get(), name, hdf5::kLegacyUnitAttribute);
              id.columns.push_back(unit.empty() ? name : std::string(name) + " [" + unit + "]");
              if (k == 0) {
                const hdf5::Hid d(H5Dopen2(grp.get(), name, H5P_DEFAULT), H5Dclose);
                const hdf5::Hid space(d.valid() ? H5Dget_space(d.get()) : -1, H5Sclose);
                hsize_t n = 0;
                if (space.valid() && H5Sget_simple_extent_ndims(space.get()) == 1 &&
                    H5Sget_simple_extent_dims(space.get(), &n, nullptr) >= 0)
                  id.rows = static_cast<std::size_t>(n);
              }
            }
          break;
        }
      }
  H5Eclear2(H5E_DEFAULT);
}

}  // namespace

FileIdentity identify_file(const fs::path& file) {
  FileIdentity id;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    id.kind = FileKind::missing;
    return id;
  }
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  in.read(head, sizeof head);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  if (got == sizeof head && std::memcmp(head, kHdf5Signature, sizeof head) == 0) {
    identify_hdf5(file, id);
  } else if (got == sizeof head && std::memcmp(head, kStateMagic, sizeof head) == 0) {
    id.kind = FileKind::state_buffer;
  } else {
    std::size_t k = 0;
    while (k < got && (head[k] == ' ' || head[k] == '\n' || head[k] == '\t' || head[k] == '\r')) ++k;
    bool printable = got > 0;
    for (std::size_t i = 0; i < got; ++i)
      printable = printable && (static_cast<unsigned char>(head[i]) >= 0x20 || head[i] == '\n' || head[i] == '\r' ||
                                head[i] == '\t');
    if (k < got && head[k] == '{') id.kind = FileKind::json;
    else if (printable) id.kind = FileKind::text;
  }
  return id;
}

}  // namespace dem
