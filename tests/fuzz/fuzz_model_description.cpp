// Fuzz target: the master's modelDescription.xml reader (fmi_wrapper/master), as
// `thermodem cosim` and the FMI tests read an unpacked FMU's description.
#include "fuzz_support.hpp"

#include "master/fmu_archive.hpp"
#include "master/model_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static thermodem::fuzz::ScratchFile file("modelDescription.xml");
  try {
    const fmi_master::ModelDescription md = fmi_master::read_model_description(file.write(data, size));
    for (const fmi_master::ModelVariable& v : md.variables) (void)md.find(v.name);
  } catch (const fmi_master::MasterError&) {
  }
  return 0;
}
