// Sample files: a SampleGeometry in HDF5 (layout in checkpoints/FORMAT.md, "Sample file").
#pragma once

#include "thermodem/core/sample_geometry.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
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

// What the build of a sample counted that its geometry does not hold (SampleStats'
// delaunay_edges and dropped_edges): the optional root attributes /delaunay_edges and
// /dropped_edges of a sample file, both or neither.
struct SampleBuildCounts {
  std::uint64_t delaunay_edges = 0;
  std::uint64_t dropped_edges = 0;
};

// Writes atomically: to "<file>.tmp-<pid>" in the same folder, flushed and closed, then
// renamed over `file`. Validates `s` first (see read_sample). With `counts`, the file holds
// them too. Throws SampleFileError.
void write_sample(const SampleGeometry& s, const std::filesystem::path& file,
                  const std::optional<SampleBuildCounts>& counts = std::nullopt);

// Reads and validates: sizes consistent, phases known, radii > 0, positions finite, bonds
// with i < j < N sorted without duplicates, face ids < N sorted without duplicates. With
// `counts`, it gets the file's build counts, or nullopt for a file without them.
// Throws SampleFileError.
SampleGeometry read_sample(const std::filesystem::path& file,
                           std::optional<SampleBuildCounts>* counts = nullptr);

namespace detail {
// For tests only: writes a file claiming `format_version`, without the object at
// `omit_path` (e.g. "/elements/radius") when it is not empty. Not atomic, no validation.
void write_sample_for_test(const SampleGeometry& s, const std::filesystem::path& file,
                           int format_version, const std::string& omit_path = {});
}  // namespace detail

}  // namespace dem
