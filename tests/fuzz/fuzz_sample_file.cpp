// Fuzz target: the HDF5 sample file reader (checkpoints/sample_file.cpp), as a scenario's
// `sample.load` and `thermodem pack`'s readers use it; an accepted sample is then bonded
// into an engine with the default scenario's glass, as `thermodem run` does, and stepped
// once. HDF5 itself is not instrumented (see fuzz_checkpoint_hdf5.cpp).
#include "fuzz_support.hpp"

#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/engine/engine.hpp"

#include <limits>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static thermodem::fuzz::ScratchFile file("sample.h5");
  dem::SampleGeometry g;
  try {
    g = dem::read_sample(file.write(data, size));
  } catch (const dem::SampleFileError&) {
    return 0;
  }
  // The materials of scenarios/default.yaml (phase 0 glass, phase 1 alumina).
  static const dem::Material glass{"glass", 7.60123451e11, 0.268088, 0.3, 11.6e-6, 2570, 34.3628872e6};
  static const dem::Material alumina{"alumina", 2.70917356e13, 0.1, 0.3, 7.6e-6, 3970,
                                     std::numeric_limits<double>::infinity()};
  dem::EngineSettings settings;
  settings.threads = 1;
  try {
    dem::Engine engine(g, {glass, alumina}, settings);
    engine.iterate(1);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
