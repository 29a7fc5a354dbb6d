// Sample files: a SampleGeometry in HDF5 (layout in checkpoints/FORMAT.md, "Sample file").
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace dem {

// Thrown for a sample file that cannot be written or read: missing, not HDF5, truncated,
// incomplete, of another format version, or inconsistent. The message names the file and,
// where there is one, the dataset or attribute at fault.
struct SampleFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kSampleFormatVersion = 1;

// Writes atomically: to "<file>.tmp-<pid>" in the same folder, flushed and closed, then
// renamed over `file`. Validates `s` first (see read_sample). Throws SampleFileError.
void write_sample(const SampleGeometry& s, const std::filesystem::path& file);

// Reads and validates: sizes consistent, phases known, radii > 0, positions finite, bonds
// with i < j < N sorted without duplicates, face ids < N sorted without duplicates.
// Throws SampleFileError.
SampleGeometry read_sample(const std::filesystem::path& file);

namespace detail {
// For tests only: writes a file claiming `format_version`, without the object at
// `omit_path` (e.g. "/elements/radius") when it is not empty. Not atomic, no validation.
void write_sample_for_test(const SampleGeometry& s, const std::filesystem::path& file,
                           int format_version, const std::string& omit_path = {});
}  // namespace detail

}  // namespace dem
