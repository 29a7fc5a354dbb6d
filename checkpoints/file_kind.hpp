// What a file thermodem wrote is, from its first bytes and (HDF5) its root attributes, so that
// `thermodem inspect` can read any of them or name what a file is when it refuses it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace dem {

enum class FileKind {
  missing,       // no such file (or not a regular file)
  checkpoint,    // HDF5, /format "thermodem-checkpoint"
  sample,        // HDF5, /format "thermodem-sample" (pack, sample.load)
  table,         // HDF5 table: timeseries.h5, history.h5, a sweep's results.h5 (table_file.hpp)
  other_hdf5,    // an HDF5 file none of those
  state_buffer,  // a serialized state: the checkpoint's Boost buffer (FMU states, --via-buffer)
  json,          // starts with '{' (summary.json, timings.json, a run or sweep record)
  text,          // other text (CSV tables, ParaView .pvd/.vtu files)
  other,         // none of these
};

struct FileIdentity {
  FileKind kind = FileKind::other;
  std::string format;  // HDF5: the /format attribute, if any
  std::string group;   // table: its group (timeseries, history, results)
  std::string title;   // table: the group's title attribute
  std::vector<std::string> columns;  // table: its datasets ("name [unit]")
  std::size_t rows = 0;              // table: the length of its first dataset
  bool opened = true;                // HDF5: false when HDF5 could not open it (truncated, damaged)
};

// Never throws for an unreadable or damaged file: it is then `other` (or `missing`).
FileIdentity identify_file(const std::filesystem::path& file);

}  // namespace dem
