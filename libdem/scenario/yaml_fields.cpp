#include "thermodem/scenario/yaml_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace dem::scenario_detail {

namespace {

std::string line_suffix(const YAML::Node& where) {
  if (!where.IsDefined()) return {};
  const YAML::Mark mark = where.Mark();
  if (mark.is_null()) return {};
  return " (line " + std::to_string(mark.line + 1) + ")";
}

// Quoted scalars (and explicit !!str) are strings, never numbers.
bool is_quoted(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "!" || tag == "tag:yaml.org,2002:str";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Parses the whole of `s` as a decimal floating-point number (YAML's .inf/.nan included).
// Locale-independent.
std::optional<double> parse_double(const std::string& s) {
  const std::string l = lower(s);
  if (l == ".inf" || l == "+.inf") return std::numeric_limits<double>::infinity();
  if (l == "-.inf") return -std::numeric_limits<double>::infinity();
  if (l == ".nan") return std::numeric_limits<double>::quiet_NaN();
  const char* first = s.data();
  const char* last = s.data() + s.size();
  const bool plus = first != last && *first == '+';
  if (plus) ++first;
  if (first == last || (plus && *first == '-')) return std::nullopt;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range) return std::nullopt;
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return v;
}

// The scalar text of a plain scalar, or an error naming the expected kind.
const std::string& plain_scalar(const Context& ctx, const Field& f, const std::string& expected) {
  if (!f.node.IsScalar() || is_quoted(f.node))
    fail(ctx, f.node, f.path + " must be " + expected + ", got " + describe(f.node));
  return f.node.Scalar();
}

}  // namespace

void fail(const Context& ctx, const YAML::Node& where, const std::string& message) {
  if (ctx.overrides.empty()) throw ScenarioError(ctx.origin + ": " + message + line_suffix(where));
  // The longest override key the message's key path starts with (at a key boundary).
  const std::string* best = nullptr;
  std::size_t best_length = 0;
  for (const std::string& o : ctx.overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) continue;
    const std::string key = o.substr(0, eq);
    if (message.compare(0, key.size(), key) != 0) continue;
    const char next = message.size() > key.size() ? message[key.size()] : ' ';
    if ((next == ' ' || next == ':' || next == '.' || next == '[' || next == ',') && key.size() > best_length) {
      best = &o;
      best_length = key.size();
    }
  }
  throw ScenarioError(ctx.origin + ": " + message + (best ? " (from --set '" + *best + "')" : std::string()));
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null (no value)";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar: {
      std::string s = node.Scalar();
      if (s.size() > 80) s = s.substr(0, 77) + "...";
      return is_quoted(node) ? "\"" + s + "\"" : s;
    }
    default:
      return "nothing";
  }
}

bool Range::contains(double v) const {
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

Range any_finite() { return Range{}; }

Range greater_than(double lo) {
  Range r;
  r.lo = lo;
  r.lo_open = true;
  r.text = "> " + shortest_text(lo);
  return r;
}

Range at_least(double lo) {
  Range r;
  r.lo = lo;
  r.text = ">= " + shortest_text(lo);
  return r;
}

Range interval(double lo, bool lo_open, double hi, bool hi_open) {
  Range r;
  r.lo = lo;
  r.hi = hi;
  r.lo_open = lo_open;
  r.hi_open = hi_open;
  r.text = std::string("in ") + (lo_open ? "(" : "[") + shortest_text(lo) + ", " +
           shortest_text(hi) + (hi_open ? ")" : "]");
  return r;
}

Map::Map(const Context& ctx, const Field& field, std::vector<std::string> allowed,
         bool null_is_empty)
    : ctx_(ctx), field_(field), allowed_(std::move(allowed)) {
  const std::string what = field_.path.empty() ? std::string("the scenario") : field_.path;
  if (field_.node.IsNull() && null_is_empty) return;
  if (!field_.node.IsMap())
    fail(ctx_, field_.node,
         what + " must be a map with keys " + allowed_list() + ", got " + describe(field_.node));
  for (const auto& entry : field_.node) {
    const YAML::Node key = entry.first;  // copies: iterator values are temporaries
    const YAML::Node value = entry.second;
    if (!key.IsScalar())
      fail(ctx_, key, what + " has a key that is " + describe(key) + "; keys must be names");
    const std::string name = key.Scalar();
    const std::string path = child_path(name);
    if (std::find(allowed_.begin(), allowed_.end(), name) == allowed_.end())
      fail(ctx_, key, path + ": unknown key; allowed keys " +
                          (field_.path.empty() ? std::string("at top level") : "in " + field_.path) +
                          ": " + allowed_list());
    for (const auto& [seen, seen_field] : entries_)
      if (seen == name) fail(ctx_, key, path + " is given twice");
    entries_.emplace_back(name, Field{value, path});
  }
}

Map::Map(const Context& ctx, const Field& field, const char* section, bool null_is_empty)
    : Map(ctx, field, scenario_section_keys(section), null_is_empty) {
  section_ = section;
}

std::optional<Field> Map::optional(const std::string& key) const {
  if (section_) (void)scenario_key(*section_, key);  // throws for a key the table lacks
  for (const auto& [name, f] : entries_)
    if (name == key) return f;
  return std::nullopt;
}

Field Map::required(const std::string& key) const {
  if (section_ && scenario_key(*section_, key).need == KeyNeed::optional)
    throw std::logic_error("scenario reader: " + child_path(key) + " read as required, the key table says optional");
  if (auto f = optional(key)) return *f;
  fail(ctx_, field_.node, child_path(key) + " is required but missing");
}

std::string Map::child_path(const std::string& key) const {
  return field_.path.empty() ? key : field_.path + "." + key;
}

std::string Map::allowed_list() const {
  std::string out;
  for (std::size_t k = 0; k < allowed_.size(); ++k) out += (k ? ", " : "") + allowed_[k];
  return out;
}

const ScenarioKey& Map::entry(const Field& f, KeyKind kind, KeyKind or_kind) const {
  const std::string prefix = field_.path.empty() ? std::string() : field_.path + ".";
  if (!section_ || f.path.compare(0, prefix.size(), prefix) != 0)
    throw std::logic_error("scenario reader: " + f.path + " is not a field of the section map " + field_.path);
  const ScenarioKey& k = scenario_key(*section_, f.path.substr(prefix.size()));
  if (k.kind != kind && k.kind != or_kind)
    throw std::logic_error("scenario reader: " + f.path + " read as another type than the key table's " +
                           scenario_key_type(k));
  return k;
}

double Map::number(const Field& f) const {
  const ScenarioKey& k = entry(f, KeyKind::number, KeyKind::number);
  Range r;
  r.lo = k.lo;
  r.hi = k.hi;
  r.lo_open = k.lo_open;
  r.hi_open = k.hi_open;
  r.text = k.range_text;
  return read_number(ctx_, f, r);
}

double Map::number_or_inf(const Field& f) const {
  (void)entry(f, KeyKind::number_or_inf, KeyKind::number_or_inf);
  return read_positive_or_inf(ctx_, f);
}

long long Map::integer(const Field& f) const {
  const ScenarioKey& k = entry(f, KeyKind::integer, KeyKind::integer);
  return read_integer(ctx_, f, k.min, k.max);
}

std::uint64_t Map::unsigned_integer(const Field& f) const {
  (void)entry(f, KeyKind::unsigned_integer, KeyKind::unsigned_integer);
  return read_uint64(ctx_, f);
}

std::string Map::string(const Field& f) const {
  (void)entry(f, KeyKind::string, KeyKind::path);
  return read_string(ctx_, f);
}

bool Map::flag(const Field& f) const {
  (void)entry(f, KeyKind::flag, KeyKind::flag);
  return read_choice(ctx_, f, {"false", "true"}) == 1;
}

std::size_t Map::choice(const Field& f) const {
  return read_choice(ctx_, f, entry(f, KeyKind::choice, KeyKind::choice).choices);
}

double read_number(const Context& ctx, const Field& f, const Range& range) {
  const std::string expected = range.text.empty() ? "a number" : "a number " + range.text;
  const std::string& s = plain_scalar(ctx, f, expected);
  const std::optional<double> v = parse_double(s);
  if (!v) fail(ctx, f.node, f.path + " must be " + expected + ", got " + describe(f.node));
  if (!std::isfinite(*v))
    fail(ctx, f.node, f.path + " must be a finite number, got " + describe(f.node));
  if (!range.contains(*v))
    fail(ctx, f.node, f.path + " must be " + range.text + ", got " + describe(f.node));
  return *v;
}

std::vector<std::pair<double, double>> read_time_points(const Context& ctx, const Field& f, std::size_t min_points,
                                                        const Range& t_range, const Range& value_range,
                                                        const std::string& value_name) {
  const std::string pair = "[t_s, " + value_name + "]";
  if (!f.node.IsSequence() || f.node.size() < min_points)
    fail(ctx, f.node, f.path + " must be a list of at least " + std::to_string(min_points) + " " + pair +
                          " pair(s), got " + describe(f.node));
  std::vector<std::pair<double, double>> points;
  for (std::size_t k = 0; k < f.node.size(); ++k) {
    const Field item{f.node[k], f.path + "[" + std::to_string(k) + "]"};
    if (!item.node.IsSequence() || item.node.size() != 2)
      fail(ctx, item.node, item.path + " must be a pair " + pair + ", got " + describe(item.node));
    const double t = read_number(ctx, Field{item.node[0], item.path + "[0]"}, t_range);
    const double v = read_number(ctx, Field{item.node[1], item.path + "[1]"}, value_range);
    if (!points.empty() && !(t > points.back().first))
      fail(ctx, item.node, item.path + "[0] must be greater than the previous time " + shortest_text(points.back().first) +
                               " s (times increase strictly), got " + shortest_text(t));
    points.emplace_back(t, v);
  }
  return points;
}

double read_positive_or_inf(const Context& ctx, const Field& f) {
  const std::string expected = "a number > 0 or \"inf\"";
  if (f.node.IsScalar()) {
    const std::string l = lower(f.node.Scalar());
    if (l == "inf" || l == "+inf" || l == ".inf" || l == "+.inf")
      return std::numeric_limits<double>::infinity();
  }
  const std::string& s = plain_scalar(ctx, f, expected);
  const std::optional<double> v = parse_double(s);
  if (!v || std::isnan(*v) || !(*v > 0))
    fail(ctx, f.node, f.path + " must be " + expected + ", got " + describe(f.node));
  return *v;
}

long long read_integer(const Context& ctx, const Field& f, long long min, long long max) {
  const std::string range = max == std::numeric_limits<long long>::max()
                                ? ">= " + std::to_string(min)
                                : "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const std::string expected = "an integer " + range;
  const std::string& s = plain_scalar(ctx, f, expected);
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  bool ok = ec == std::errc() && ptr == last && first != last && *first != '+' &&
            !(s[0] == '+' && *first == '-');
  if (!ok && ec != std::errc::result_out_of_range) {
    // Also accept an integral number written in exponent form, e.g. 1e4.
    const std::optional<double> d = parse_double(s);
    if (d && std::isfinite(*d) && std::floor(*d) == *d && std::fabs(*d) < 9.0e15) {
      v = static_cast<long long>(*d);
      ok = true;
    }
  }
  if (!ok || v < min || v > max)
    fail(ctx, f.node, f.path + " must be " + expected + ", got " + describe(f.node));
  return v;
}

std::uint64_t read_uint64(const Context& ctx, const Field& f) {
  const std::string expected = "an unsigned integer (>= 0)";
  const std::string& s = plain_scalar(ctx, f, expected);
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  bool ok = ec == std::errc() && ptr == last && first != last && *first != '+' && *first != '-';
  if (!ok && ec != std::errc::result_out_of_range) {
    const std::optional<double> d = parse_double(s);
    if (d && std::isfinite(*d) && std::floor(*d) == *d && *d >= 0 && *d < 9.0e15) {
      v = static_cast<std::uint64_t>(*d);
      ok = true;
    }
  }
  if (!ok) fail(ctx, f.node, f.path + " must be " + expected + ", got " + describe(f.node));
  return v;
}

std::string read_string(const Context& ctx, const Field& f, bool allow_empty) {
  if (!f.node.IsScalar())
    fail(ctx, f.node, f.path + " must be a string, got " + describe(f.node));
  const std::string& s = f.node.Scalar();
  if (s.empty() && !allow_empty)
    fail(ctx, f.node, f.path + " must be a non-empty string, got \"\"");
  return s;
}

std::size_t read_choice(const Context& ctx, const Field& f,
                        const std::vector<std::string>& choices) {
  std::string list;
  for (std::size_t k = 0; k < choices.size(); ++k) list += (k ? ", " : "") + choices[k];
  if (f.node.IsScalar()) {
    const auto it = std::find(choices.begin(), choices.end(), f.node.Scalar());
    if (it != choices.end()) return static_cast<std::size_t>(it - choices.begin());
  }
  fail(ctx, f.node, f.path + " must be one of " + list + ", got " + describe(f.node));
}

}  // namespace dem::scenario_detail
