// Fuzz target: `--set KEY=VALUE` overrides (libdem/scenario/overrides.cpp) on the bundled
// default scenario, then the validation of the text they give, as `thermodem run --set`
// does. Each line of the input is one override.
#include "fuzz_support.hpp"

#include "thermodem/scenario/overrides.hpp"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path base = thermodem::fuzz::source_dir() / "scenarios";
  static const std::string scenario = [] {
    std::ifstream in(base / "default.yaml", std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  std::vector<std::string> sets;
  std::string line;
  std::istringstream in{std::string(thermodem::fuzz::as_text(data, size))};
  while (std::getline(in, line)) sets.push_back(line);
  try {
    const std::string text = dem::apply_overrides(scenario, sets, "default.yaml");
    const dem::Scenario s = dem::parse_scenario(text, "default.yaml", base);
    (void)s;
  } catch (const dem::ScenarioError&) {
  }
  return 0;
}
