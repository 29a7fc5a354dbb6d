// The FMU fuzz targets call the built FMU library (thermodem.so, linked like any master's
// dlopen would bind it) through its exported fmi2* functions only, with a silent logger and
// a resources folder holding tests/fuzz/data/tiny_loaded.yaml as scenario.yaml and the
// 64-element sample of tiny.yaml it loads, so that an instance that reaches initialization
// reads a small file instead of packing a sample.
#pragma once

#include "fuzz_support.hpp"

#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/scenario_setup.hpp"

#include "fmi2/fmi2Functions.h"
#include "fmu/variables.hpp"

#include <cstdarg>
#include <string>

namespace thermodem::fuzz {

inline void silent_logger(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...) {}

inline const fmi2CallbackFunctions& fmu_callbacks() {
  static const fmi2CallbackFunctions cb{silent_logger, nullptr, nullptr, nullptr, nullptr};
  return cb;
}

// file:// URI of a scratch resources folder (made once per process, removed at exit).
inline const std::string& fmu_resources_uri() {
  struct Folder {
    fs::path dir;
    Folder() {
      const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
      dir = base / ("thermodem-fuzz-" + std::to_string(::getpid()) + "-resources");
      fs::create_directories(dir);
      fs::copy_file(source_dir() / "tests/fuzz/data/tiny_loaded.yaml", dir / "scenario.yaml",
                    fs::copy_options::overwrite_existing);
      dem::SampleStats stats;
      dem::write_sample(dem::make_sample(dem::read_scenario(source_dir() / "tests/fuzz/data/tiny.yaml"), stats),
                        dir / "sample.h5");
    }
    ~Folder() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Folder folder;
  static const std::string uri = "file://" + folder.dir.string();
  return uri;
}

inline fmi2Component instantiate(const char* resources_uri) {
  static const std::string guid = thermodem::fmu::instantiation_token();
  return fmi2Instantiate("fuzz", fmi2CoSimulation, guid.c_str(), resources_uri, &fmu_callbacks(), fmi2False,
                         fmi2False);
}

// Reads every variable of the table through the getters (errors are fine; crashes are not).
inline void read_every_variable(fmi2Component c) {
  for (const thermodem::fmu::Variable& v : thermodem::fmu::variables()) {
    const fmi2ValueReference vr = v.vr;
    if (v.type == thermodem::fmu::Type::real) {
      fmi2Real x = 0;
      fmi2GetReal(c, &vr, 1, &x);
    } else if (v.type == thermodem::fmu::Type::integer) {
      fmi2Integer x = 0;
      fmi2GetInteger(c, &vr, 1, &x);
    } else {
      fmi2String x = nullptr;
      fmi2GetString(c, &vr, 1, &x);
    }
  }
}

}  // namespace thermodem::fuzz
