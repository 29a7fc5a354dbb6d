// Packs the FMU's bundled sample (resources/sample.h5) at build time through the scenario
// setup, as `thermodem pack` does, without building or running the driver.
// Usage: thermodem_fmu_pack ELEMENTS SIDE_M SEED OUTPUT.h5
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/scenario_setup.hpp"

#include <cstdio>
#include <exception>
#include <string>

namespace {

// The whole argument as a number, or an error naming it.
template <class T>
T parse(const char* what, const std::string& text, T (*convert)(const std::string&, std::size_t*)) {
  std::size_t used = 0;
  T value{};
  try {
    value = convert(text, &used);
  } catch (const std::exception&) {
    used = std::string::npos;
  }
  if (used != text.size()) throw std::runtime_error(std::string(what) + ": expected a number, got '" + text + "'");
  return value;
}

unsigned long long to_ull(const std::string& s, std::size_t* n) { return std::stoull(s, n); }
double to_double(const std::string& s, std::size_t* n) { return std::stod(s, n); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: thermodem_fmu_pack ELEMENTS SIDE_M SEED OUTPUT.h5\n");
    return 2;
  }
  try {
    dem::Scenario scenario;
    dem::PackingSpec& spec = scenario.sample.build.emplace();
    spec.elements = parse("ELEMENTS", argv[1], to_ull);
    spec.box_side_m = parse("SIDE_M", argv[2], to_double);
    spec.seed = parse("SEED", argv[3], to_ull);
    dem::SampleStats stats;
    dem::write_sample(dem::make_sample(scenario, stats), argv[4]);
    std::printf("%s: %zu elements, %zu bonds\n", argv[4], stats.elements, stats.bonds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "thermodem_fmu_pack: %s\n", e.what());
    return 2;
  }
  return 0;
}
