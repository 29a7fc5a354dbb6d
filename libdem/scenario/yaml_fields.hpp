// Internal to the scenario reader: strict, path-aware access to a yaml-cpp tree. Every
// failure throws ScenarioError "<origin>: <dotted.key.path> <what was wrong> (line N)".
#pragma once

#include "thermodem/core/number_text.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/scenario_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dem::scenario_detail {

// Where the text came from, for messages.
struct Context {
  std::string origin;
  // The KEY=VALUE overrides (--set) applied to the text: its lines are those of the re-emitted
  // YAML, not of a file, so an error quotes the override of its key instead of a line, and
  // gives no line for another key.
  std::vector<std::string> overrides;
};

// A value in the tree and its full key path, e.g. "stages[1].tensile.max_strain".
struct Field {
  YAML::Node node;
  std::string path;
};

// Throws ScenarioError "<origin>: <message> (line N)", the line taken from `where` if known;
// with overrides, "<origin>: <message> (from --set 'KEY=VALUE')" when the message is about KEY
// or a key under it (it starts with that key path).
[[noreturn]] void fail(const Context& ctx, const YAML::Node& where, const std::string& message);

// How a node reads in a message: the scalar as written ("abc" quoted if it was quoted),
// or "a map", "a list", "null (no value)".
std::string describe(const YAML::Node& node);

// An allowed interval of numbers; `text` is how messages state it ("> 0", "in [0, 1)").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string text;  // empty: any finite number

  bool contains(double v) const;
};
Range any_finite();
Range greater_than(double lo);
Range at_least(double lo);
Range interval(double lo, bool lo_open, double hi, bool hi_open);

// A map node whose keys are checked against an allowed list on construction: a non-map,
// a non-scalar key, a duplicate key or a key not in `allowed` is an error. A null node (a
// key with nothing under it) reads as an empty map when `null_is_empty`.
//
// A Map of a scenario section (a section name of the key table, scenario_keys.hpp) takes its
// allowed keys from the table, and reads its values through it: optional() and required()
// of a key the table does not have, or required() of one it says is optional, throw
// std::logic_error (a reader bug), and the typed reads below take the value's type, range and
// choices from the key's entry.
class Map {
 public:
  Map(const Context& ctx, const Field& field, std::vector<std::string> allowed,
      bool null_is_empty = true);
  Map(const Context& ctx, const Field& field, const char* section, bool null_is_empty);

  std::optional<Field> optional(const std::string& key) const;
  Field required(const std::string& key) const;

  // A section map's typed reads of one of its fields (from optional() or required()).
  double number(const Field& f) const;
  double number_or_inf(const Field& f) const;  // a number > 0 or "inf"
  long long integer(const Field& f) const;
  std::uint64_t unsigned_integer(const Field& f) const;
  std::string string(const Field& f) const;
  bool flag(const Field& f) const;
  std::size_t choice(const Field& f) const;   // the index into the key's choices
  bool has(const std::string& key) const { return optional(key).has_value(); }
  const std::vector<std::pair<std::string, Field>>& entries() const { return entries_; }
  const Field& field() const { return field_; }
  std::string child_path(const std::string& key) const;
  std::string allowed_list() const;

 private:
  // The table entry of the key whose field `f` is, checked to be of `kind` (or `or_kind`).
  const ScenarioKey& entry(const Field& f, KeyKind kind, KeyKind or_kind) const;

  const Context& ctx_;
  Field field_;
  std::optional<std::string> section_;
  std::vector<std::string> allowed_;
  std::vector<std::pair<std::string, Field>> entries_;
};

// Typed reads. Numbers must be plain (unquoted) scalars; quoted text is a string.
double read_number(const Context& ctx, const Field& f, const Range& range);
// A number > 0 or the string "inf" (also .inf), which gives +infinity.
double read_positive_or_inf(const Context& ctx, const Field& f);
long long read_integer(const Context& ctx, const Field& f, long long min,
                       long long max = std::numeric_limits<long long>::max());
std::uint64_t read_uint64(const Context& ctx, const Field& f);
std::string read_string(const Context& ctx, const Field& f, bool allow_empty = false);
// A list of at least `min_points` pairs [t_s, value], t in `t_range` and increasing strictly,
// each value in `value_range`. `value_name` names the value in messages (e.g. "T_K").
std::vector<std::pair<double, double>> read_time_points(const Context& ctx, const Field& f, std::size_t min_points,
                                                        const Range& t_range, const Range& value_range,
                                                        const std::string& value_name);
// One of `choices`; returns its index.
std::size_t read_choice(const Context& ctx, const Field& f, const std::vector<std::string>& choices);

}  // namespace dem::scenario_detail
