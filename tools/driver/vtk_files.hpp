// Reading back the ParaView files thermodem writes (cli/snapshots.hpp): a snapshot's header and
// field data (.vtu, raw appended data) and a collection's entries (.pvd), for `thermodem
// inspect` and for continuing a run's snapshots.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace thermodem {

struct VtuArray {
  std::string name, type;  // "radius", "Float64"
  int components = 1;
};

struct VtuSummary {
  std::uint64_t points = 0, cells = 0;  // elements, bonds
  double T_K = 0, time_s = 0;           // the field data
  std::uint64_t iteration = 0, broken_bonds = 0;
  std::vector<VtuArray> point_arrays, cell_arrays;
  std::uint64_t bytes = 0;  // the file's size
};

// A snapshot of write_vtu(). Throws std::invalid_argument naming the file for a file that is
// not one (another VTK file, no field data) or whose appended data is cut short (truncated).
VtuSummary read_vtu(const std::filesystem::path& file);

struct PvdEntry {
  double time = 0;
  std::string file;  // as written: relative to the collection's folder
};

// The data sets of a collection, in file order. Throws std::invalid_argument naming the file
// for one that is not a VTK Collection.
std::vector<PvdEntry> read_pvd(const std::filesystem::path& file);

}  // namespace thermodem
