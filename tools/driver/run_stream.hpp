// A text file a run appends to as it goes (timeseries.csv, history.csv): written as
// DIR/<name>.partial while the run is unfinished and renamed to DIR/<name> when it ends.
// Appends are buffered; sync() writes them out and fsyncs, and returns the position (length,
// checksum) a checkpoint records, so that a resumed run keeps exactly the part written up to
// its checkpoint and appends the rest: the finished file is the uninterrupted run's, byte for
// byte.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace thermodem {

class RunStream {
 public:
  explicit RunStream(std::filesystem::path target);
  ~RunStream();
  RunStream(const RunStream&) = delete;
  RunStream& operator=(const RunStream&) = delete;

  // An empty file (any partial file of the same name is replaced).
  void start();
  // Continues the run's file from its first p.bytes bytes, taken from `from_dir`'s
  // <name>.partial or <name> (an unfinished or a finished run), whichever holds that many
  // bytes with checksum p.checksum: in place when `from_dir` is this file's folder, else
  // copied. Returns false, changing nothing, when neither does (`why` gets the reason).
  bool restore(const std::filesystem::path& from_dir, const dem::StreamPosition& p, std::string& why);
  bool started() const { return fd_ >= 0; }

  void append(std::string_view text);
  // Everything appended so far (written out or not).
  dem::StreamPosition position() const { return pos_; }
  // Writes out the buffer and fsyncs the file; returns position().
  dem::StreamPosition sync();
  // sync(), then renames <name>.partial onto <name> (nothing when never started).
  void commit();

  const std::filesystem::path& target() const { return target_; }

 private:
  void write_out();
  std::filesystem::path target_, partial_;
  int fd_ = -1;
  std::string buffer_;
  dem::StreamPosition pos_;
};

// A column of such a file: its header in the CSV ("sigma_xx [Pa]"), its dataset in HDF5
// ("sigma_xx") and unit; text columns (the stage names) are stored as strings.
struct CsvColumn {
  std::string csv_name, h5_name, unit;
  bool text = false;
};

// Writes the rows of `csv` (whose header must be `columns`' csv names) as `h5`: one dataset
// per column under /<group>, numbers parsed back exactly (the CSV carries 17 digits), empty
// fields as NaN. Throws std::runtime_error naming the file, line and column of a bad field.
void write_csv_as_hdf5(const std::filesystem::path& csv, const std::filesystem::path& h5, const std::string& group,
                       const std::string& title, const std::vector<CsvColumn>& columns);

}  // namespace thermodem
