// Fuzz target: the strings a master hands the FMU (fmi_wrapper/fmu): fmuResourceLocation
// (a file URI, fmu/resources.cpp), the log categories of fmi2SetDebugLogging, and the string
// parameters `scenario` and `boundary` (fmi2SetString), then initialization, which reads the
// scenario the parameter names (relative to the resources folder, which holds the tiny
// scenario as scenario.yaml) and builds its sample, and fmi2GetString.
// Input: fields separated by NUL bytes: resource URI, scenario, boundary, categories...
// (missing fields keep the defaults: the scratch resources, the parameters' start values).
#include "fmu_harness.hpp"

#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace thermodem::fuzz;
  std::vector<std::string> fields;
  const std::string_view in = as_text(data, size);
  for (std::size_t at = 0; at <= in.size();) {
    const std::size_t end = std::min(in.find('\0', at), in.size());
    fields.emplace_back(in.substr(at, end - at));
    at = end + 1;
  }
  fmi2Component c = instantiate(fields[0].c_str());
  if (!c) c = instantiate(fmu_resources_uri().c_str());
  if (!c) std::abort();
  if (fields.size() > 3) {
    std::vector<fmi2String> categories;
    for (std::size_t k = 3; k < fields.size(); ++k) categories.push_back(fields[k].c_str());
    fmi2SetDebugLogging(c, fmi2True, categories.size(), categories.data());
  }
  const fmi2ValueReference scenario = thermodem::fmu::vr::scenario, boundary = thermodem::fmu::vr::boundary;
  if (fields.size() > 1) {
    const fmi2String s = fields[1].c_str();
    fmi2SetString(c, &scenario, 1, &s);
  }
  if (fields.size() > 2) {
    const fmi2String s = fields[2].c_str();
    fmi2SetString(c, &boundary, 1, &s);
  }
  fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  if (fmi2EnterInitializationMode(c) == fmi2OK && fmi2ExitInitializationMode(c) == fmi2OK) read_every_variable(c);
  fmi2String back[2] = {nullptr, nullptr};
  const fmi2ValueReference both[2] = {scenario, boundary};
  fmi2GetString(c, both, 2, back);
  fmi2Terminate(c);
  fmi2FreeInstance(c);
  return 0;
}
