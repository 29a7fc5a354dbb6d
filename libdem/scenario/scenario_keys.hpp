// The keys a scenario may hold: one table, which the scenario reader itself reads through (each
// map's allowed keys, each value's type, range, choices and whether it is required; see
// scenario_reader.cpp), and from which docs/scenarios.md is generated (`thermodem keys`), so
// that the documentation lists exactly what the reader accepts.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace dem {

// What a key's value must be.
enum class KeyKind {
  map,            // a map of the keys of section `<section>.<key>`
  list,           // a list (its items described in `meaning`, or section `<section>.<key>[]`)
  string,         // a non-empty string
  path,           // a file name, relative to the scenario file's folder unless absolute
  number,         // a plain number in [lo, hi] (open ends as flagged)
  number_or_inf,  // a number > 0 or "inf"
  integer,        // an integer in [min, max] (1e4 style allowed)
  unsigned_integer,
  flag,           // true or false
  choice,         // one of `choices`
};

// When a key must be given.
enum class KeyNeed {
  required,
  optional,
  conditional,  // required or refused depending on other keys: `when` says how
};

struct ScenarioKey {
  std::string section;  // the map holding it: "" top level, "sample.build", "stages[].schedule",
                        // "materials.<phase>" (matrix or inclusion), "(material file)"
  std::string key;
  KeyKind kind = KeyKind::number;
  std::string unit;     // SI unit of a number ("m", "K", "1/K", "Pa", "1"), or ""
  // number: the allowed interval; range_text overrides how messages and the docs state it.
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  std::string range_text;
  // integer: the allowed interval.
  long long min = std::numeric_limits<long long>::min();
  long long max = std::numeric_limits<long long>::max();
  std::vector<std::string> choices;  // choice: the allowed values, in the reader's order
  KeyNeed need = KeyNeed::optional;
  std::string when;          // conditional: when it is required (or refused)
  std::string default_text;  // the value an absent key takes (from the spec structs' defaults)
  std::string meaning;
};

// Every key, grouped by section in the order the documentation lists them.
const std::vector<ScenarioKey>& scenario_keys();

// The keys of one section (the reader's allowed list for that map), in table order.
std::vector<std::string> scenario_section_keys(const std::string& section);

// The table entry of `key` in `section`; throws std::logic_error if there is none (the reader
// asked for a key the table does not have: a bug).
const ScenarioKey& scenario_key(const std::string& section, const std::string& key);

// How the value's type and range read in a message and in the documentation: "a number > 0",
// "an integer >= 8", "one of walls, periodic", ...
std::string scenario_key_type(const ScenarioKey& k);

// docs/scenarios.md: every section, every key with its type, unit, default and meaning.
std::string scenario_keys_markdown();

}  // namespace dem
