// A table of columns as an HDF5 file (timeseries.h5, history.h5, a sweep's results.h5): one
// float64 dataset per numeric column under /<group> with its unit as the `units` attribute, and
// the text columns (the stage names) as fixed-width strings; the project's HDF5 properties
// (hdf5_objects.hpp). Readable with h5py, h5dump, ParaView's HDF5 readers.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace dem {

struct TableColumn {
  std::string name;             // dataset name, e.g. "sigma_xx"
  std::string unit;             // e.g. "Pa", "1"
  std::vector<double> values;   // NaN where the CSV leaves a field empty
};
struct TextColumn {
  std::string name;
  std::vector<std::string> values;
};

// Writes `file` through a temporary file in the same folder and a rename, so a failure never
// leaves a half-written file in its place. Throws AtomicWriteError (a std::runtime_error)
// naming the file.
void write_table_hdf5(const std::filesystem::path& file, const std::string& title,
                      const std::vector<TableColumn>& columns, const std::vector<TextColumn>& text,
                      const std::string& group = "timeseries");

}  // namespace dem
