#include "master/fmu_archive.hpp"

#include <zip.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <vector>

namespace fmi_master {
namespace fs = std::filesystem;

void unzip(const fs::path& fmu, const fs::path& dir) {
  int err = 0;
  zip_t* z = zip_open(fmu.c_str(), ZIP_RDONLY, &err);
  if (!z) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    const std::string what = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw MasterInputError(fmu.string() + ": not a readable FMU (zip) archive: " + what);
  }
  std::unique_ptr<zip_t, int (*)(zip_t*)> guard(z, zip_close);
  const zip_int64_t n = zip_get_num_entries(z, 0);
  std::vector<char> buf(1 << 16);
  for (zip_int64_t k = 0; k < n; ++k) {
    const char* name = zip_get_name(z, static_cast<zip_uint64_t>(k), 0);
    if (!name) continue;
    const fs::path rel = fs::path(name).lexically_normal();
    if (rel.is_absolute() || (!rel.empty() && *rel.begin() == ".."))
      throw MasterInputError(fmu.string() + ": entry '" + name + "' points outside the archive");
    const fs::path out = dir / rel;
    const std::string s = name;
    if (!s.empty() && s.back() == '/') {
      fs::create_directories(out);
      continue;
    }
    fs::create_directories(out.parent_path());
    zip_file_t* f = zip_fopen_index(z, static_cast<zip_uint64_t>(k), 0);
    if (!f) throw MasterInputError(fmu.string() + ": cannot read entry '" + s + "' (a damaged archive)");
    std::ofstream o(out, std::ios::binary);
    zip_int64_t got;
    while ((got = zip_fread(f, buf.data(), buf.size())) > 0) o.write(buf.data(), got);
    zip_fclose(f);
    if (got < 0 || !o) throw MasterError(fmu.string() + ": cannot unpack entry '" + s + "' to " + out.string());
  }
}

UnpackedFmu::UnpackedFmu(const fs::path& fmu) {
  if (!fs::is_regular_file(fmu)) throw MasterInputError(fmu.string() + ": no such FMU file (an .fmu archive expected)");
  std::string tmpl = (fs::temp_directory_path() / "thermodem-fmu-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw MasterError("cannot create a temporary folder for " + fmu.string());
  dir_ = tmpl;
  try {
    unzip(fmu, dir_);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    throw;
  }
}

UnpackedFmu::~UnpackedFmu() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

}  // namespace fmi_master
