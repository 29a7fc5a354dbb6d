// The checkpoint tests' fixture: a damaged, warmed, moving engine with every state array
// non-trivial, a stepper and a stage state with every field away from its default, and bit-for-bit
// comparisons written independently of the checkpoint's field list.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ckfix {

namespace fs = std::filesystem;

constexpr double kA = 1e-4;          // lattice spacing [m]
constexpr double kPull = 2.0;        // face velocity [m/s]: stretches x fast enough to break
constexpr double kSigmaF = 5.15e7;    // failure threshold [Pa], reached within 200 iterations

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("thermodem-test-checkpoint-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path, fs::perms::owner_all, ec);
    fs::remove_all(path, ec);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    return out;
  }
};

std::vector<char> bytes_of(const fs::path& file);
void put_bytes(const fs::path& file, const std::vector<char>& bytes);
// A 6x6x6 glass lattice pulled apart along x, warmed, with random velocities: 200 iterations
// in, some bonds are broken and every state array holds non-trivial values.
// With `field`, under a temperature field (a slope along x about 350 K) instead of 350 K.
dem::Engine make_engine(bool field = false);
dem::StepperState make_stepper();
// A tensile test's state mid-way, every field away from its default.
dem::StageState make_stage();
dem::Checkpoint make_checkpoint(const dem::Engine& e);
// Every field of a and b the same, bit for bit (Catch2 CHECKs).
void check_same(const dem::Checkpoint& a, const dem::Checkpoint& b);
// Iterates both engines n more steps and requires the same motion and damage, bit for bit.
void check_same_continuation(dem::Engine& original, dem::Engine& restarted, std::size_t n);
// A damaged checkpoint must be refused, or read back unchanged when the damage hit only
// unused bytes (space HDF5 freed while the file grew); anything else is a failure. Returns
// whether it was refused.
bool refused_or_unchanged(const fs::path& file, const dem::Checkpoint& original);

}  // namespace ckfix
