// Fuzz target: the scenario reader (libdem/scenario), YAML text -> validated Scenario.
// Relative paths in the text (sample.load, a material `file:`, a schedule `file:`) resolve
// against scenarios/, as for the bundled scenarios, so those readers are reached too.
#include "fuzz_support.hpp"

#include "thermodem/scenario/scenario.hpp"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path base = thermodem::fuzz::source_dir() / "scenarios";
  const std::string text(thermodem::fuzz::as_text(data, size));
  try {
    const dem::Scenario s = dem::parse_scenario(text, "fuzz.yaml", base);
    (void)s;
  } catch (const dem::ScenarioError&) {
  }
  return 0;
}
