// Internal to the scenario reader: the builders of the key table's entries (scenario_keys.cpp)
// and the thermal stage's block of it (thermal_keys.cpp).
#pragma once

#include "thermodem/core/number_text.hpp"
#include "thermodem/scenario/scenario_keys.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace dem::key_builders {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::string text(double v) { return shortest_text(v); }
inline std::string text(std::size_t v) { return std::to_string(v); }
inline std::string text(std::uint64_t v, int) { return std::to_string(v); }
inline std::string text(bool v, char) { return v ? "true" : "false"; }

// An interval of numbers for the table.
struct Interval {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  std::string text;
};
inline Interval finite() { return {}; }
inline Interval gt(double lo) { return {lo, kInf, true, false, ""}; }
inline Interval ge(double lo) { return {lo, kInf, false, false, ""}; }
inline Interval in(double lo, bool lo_open, double hi, bool hi_open) { return {lo, hi, lo_open, hi_open, ""}; }

inline ScenarioKey base(std::string section, std::string key, KeyKind kind, KeyNeed need, std::string dflt,
                 std::string meaning) {
  ScenarioKey k;
  k.section = std::move(section);
  k.key = std::move(key);
  k.kind = kind;
  k.need = need;
  k.default_text = std::move(dflt);
  k.meaning = std::move(meaning);
  return k;
}
inline ScenarioKey number(std::string section, std::string key, std::string unit, Interval iv, KeyNeed need,
                   std::string dflt, std::string meaning) {
  ScenarioKey k = base(std::move(section), std::move(key), KeyKind::number, need, std::move(dflt), std::move(meaning));
  k.unit = std::move(unit);
  k.lo = iv.lo;
  k.hi = iv.hi;
  k.lo_open = iv.lo_open;
  k.hi_open = iv.hi_open;
  k.range_text = iv.text;
  return k;
}
inline ScenarioKey integer(std::string section, std::string key, long long min, long long max, KeyNeed need,
                    std::string dflt, std::string meaning) {
  ScenarioKey k = base(std::move(section), std::move(key), KeyKind::integer, need, std::move(dflt), std::move(meaning));
  k.unit = "1";
  k.min = min;
  k.max = max;
  return k;
}
inline ScenarioKey choice(std::string section, std::string key, std::vector<std::string> choices, std::string dflt,
                   std::string meaning) {
  ScenarioKey k = base(std::move(section), std::move(key), KeyKind::choice, KeyNeed::optional, std::move(dflt),
                       std::move(meaning));
  k.choices = std::move(choices);
  return k;
}
inline ScenarioKey conditional(ScenarioKey k, std::string when) {
  k.need = KeyNeed::conditional;
  k.when = std::move(when);
  return k;
}

constexpr long long kNoMax = std::numeric_limits<long long>::max();
constexpr KeyNeed req = KeyNeed::required;
constexpr KeyNeed opt = KeyNeed::optional;

// The thermal stage's keys (thermal_keys.cpp).
std::vector<ScenarioKey> thermal_stage_keys();
// The stepper's mode's keys (stepper_keys.cpp).
std::vector<ScenarioKey> stepper_mode_keys();

}  // namespace dem::key_builders
