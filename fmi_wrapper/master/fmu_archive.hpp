// An FMU archive unpacked into a fresh temporary folder (removed again on destruction).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace fmi_master {

// Anything that stops the master: a missing or malformed FMU, a failed FMI call, a bad CSV.
struct MasterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Bad input to the master (an option, the FMU file, its modelDescription.xml, the schedule): the
// message names the option or file, the key and what was expected; `thermodem cosim` exits 2
// for it (a MasterError that is not one, a failed FMI call say, is a failed run: exit 1).
struct MasterInputError : MasterError {
  using MasterError::MasterError;
};

class UnpackedFmu {
 public:
  // Unzips `fmu` (libzip) into a new folder under the system temporary folder.
  explicit UnpackedFmu(const std::filesystem::path& fmu);
  ~UnpackedFmu();
  UnpackedFmu(const UnpackedFmu&) = delete;
  UnpackedFmu& operator=(const UnpackedFmu&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// Unzips `fmu` into `dir` (created). Throws MasterError.
void unzip(const std::filesystem::path& fmu, const std::filesystem::path& dir);

}  // namespace fmi_master
