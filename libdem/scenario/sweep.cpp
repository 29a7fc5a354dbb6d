#include "thermodem/scenario/sweep.hpp"

#include "thermodem/scenario/overrides.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace dem {

namespace {

using namespace scenario_detail;
namespace fs = std::filesystem;

// The YAML text of a value, as an override's VALUE: a scalar as written (quoted if it was
// quoted, so that "10" stays a string), a list or map in flow style.
std::string value_text(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  if (node.IsScalar() && node.Tag() == "!") out << YAML::DoubleQuoted << node.Scalar();
  else out << node;
  return out.c_str();
}

// The entries of a map of override keys (`set:`, `vary:`), in file order; each key a
// non-empty scalar, none twice.
std::vector<std::pair<std::string, Field>> override_entries(const Context& ctx, const Field& f) {
  if (f.node.IsNull()) return {};
  if (!f.node.IsMap())
    fail(ctx, f.node, f.path + " must be a map of scenario keys in the --set syntax (sample.build.elements: 2000), got " +
                          describe(f.node));
  std::vector<std::pair<std::string, Field>> out;
  std::set<std::string> seen;
  for (const auto& kv : f.node) {
    if (!kv.first.IsScalar() || kv.first.Scalar().empty())
      fail(ctx, kv.first, f.path + " has a key that is " + describe(kv.first) + "; keys must be scenario keys");
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) fail(ctx, kv.first, f.path + ": " + key + " appears twice");
    out.push_back({key, Field{kv.second, f.path + ": " + key}});
  }
  return out;
}

// The last dotted part of a key, list indices dropped: "stages[0].tensile.max_strain" -> "max_strain".
std::vector<std::string> key_parts(const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : key + ".") {
    if (c == '.') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  return parts;
}

// A file-name-safe version of `text`: letters, digits and . _ + - kept, anything else '_'.
std::string safe(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' || c == '-')) c = '_';
  return s;
}

// Short names for the vary keys in run ids: the last part of each key, or as many parts as
// it takes to tell the keys apart ("matrix.E_mu_Pa", "inclusion.E_mu_Pa").
std::vector<std::string> short_names(const std::vector<std::string>& keys) {
  std::vector<std::string> names(keys.size());
  for (std::size_t depth = 1;; ++depth) {
    bool deepest = true;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const auto parts = key_parts(keys[k]);
      const std::size_t n = std::min(depth, parts.size());
      if (n < parts.size()) deepest = false;
      std::string name;
      for (std::size_t p = parts.size() - n; p < parts.size(); ++p) name += (name.empty() ? "" : ".") + parts[p];
      names[k] = safe(name);
    }
    const std::set<std::string> distinct(names.begin(), names.end());
    if (distinct.size() == names.size() || deepest) return names;
  }
}

// How a value reads in a run id: its text when it is a short scalar, else "v<position>".
std::string id_value(const std::string& text, std::size_t position) {
  const bool plain = !text.empty() && text.size() <= 40 && text.find_first_of("[]{},") == std::string::npos;
  return plain ? safe(text) : "v" + std::to_string(position + 1);
}

std::string read_text_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

bool is_replicate_key(const std::string& key) {
  const auto parts = key_parts(key);
  return !parts.empty() && parts.back() == "seed";
}

Sweep read_sweep(const fs::path& file, const std::vector<std::string>& extra_set) {
  Sweep sw;
  sw.file = file;
  const Context ctx{file.string(), {}};
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ScenarioError(file.string() + ": sweep file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ": YAML syntax error: " + e.what());
  }
  const Map top(ctx, Field{root, ""}, {"scenario", "set", "vary"}, /*null_is_empty=*/false);

  // The base scenario, relative to the sweep file, valid on its own.
  const Field scenario_field = top.required("scenario");
  const fs::path given = read_string(ctx, scenario_field);
  sw.scenario_file = given.is_absolute() ? given : file.parent_path() / given;
  if (!fs::is_regular_file(sw.scenario_file, ec))
    fail(ctx, scenario_field.node, "scenario must name a scenario file, got " + describe(scenario_field.node) +
                                       " (not found: " + sw.scenario_file.string() + ")");
  const std::string base = read_text_file(sw.scenario_file);
  const std::string origin = sw.scenario_file.string();
  const fs::path base_dir = sw.scenario_file.parent_path();
  try {
    parse_scenario(base, origin, base_dir);
  } catch (const ScenarioError& e) {
    fail(ctx, scenario_field.node, "scenario " + given.string() + " is not a valid scenario: " + e.what());
  }
  // Applies `assignments` to the base and validates the result; the text, or the reader's
  // message without its origin and line (those of the overridden text, not of a file).
  auto build = [&](const std::vector<std::string>& assignments, std::string& error) {
    try {
      std::string text = apply_overrides(base, assignments, origin);
      parse_scenario(text, origin, base_dir);
      return text;
    } catch (const ScenarioError& e) {
      error = e.what();
      if (error.rfind(origin + ": ", 0) == 0) error = error.substr(origin.size() + 2);
      if (const std::size_t at = error.rfind(" (line "); at != std::string::npos && error.back() == ')')
        error = error.substr(0, at);
      return std::string();
    }
  };
  const std::string refuses = ": the base scenario " + given.string() + " does not take it: ";

  std::vector<std::string> set_assignments;
  std::set<std::string> set_keys;
  if (auto f = top.optional("set")) {
    for (const auto& [key, value] : override_entries(ctx, *f)) {
      if (value.node.IsNull()) fail(ctx, value.node, value.path + " has no value; expected the value to set");
      sw.set.push_back({key, value_text(value.node)});
      const std::string a = key + "=" + sw.set.back().second;
      std::string error;
      if (build({a}, error).empty()) fail(ctx, value.node, value.path + " = " + sw.set.back().second + refuses + error);
      set_assignments.push_back(a);
      set_keys.insert(key);
    }
    std::string error;
    if (build(set_assignments, error).empty())
      fail(ctx, f->node, f->path + ": the overrides together" + refuses + error);
  }
  // An assignment of a varied value; none for null, the base scenario's own value.
  auto assignment = [](const std::string& key, const std::string& text) {
    return text.empty() ? std::vector<std::string>{} : std::vector<std::string>{key + "=" + text};
  };
  if (auto f = top.optional("vary")) {
    for (const auto& [key, list] : override_entries(ctx, *f)) {
      if (set_keys.count(key)) fail(ctx, list.node, list.path + " is also set; a key is either set or varied");
      if (!list.node.IsSequence() || list.node.size() == 0)
        fail(ctx, list.node, list.path + " must be a non-empty list of values, got " +
                                 (list.node.IsSequence() ? std::string("an empty list") : describe(list.node)));
      sw.vary_keys.push_back(key);
      std::vector<std::string>& values = sw.vary_values.emplace_back();
      for (std::size_t k = 0; k < list.node.size(); ++k) {
        const YAML::Node v = list.node[k];
        const std::string where = list.path + "[" + std::to_string(k) + "]";  // "vary: seed[2]"
        const std::string text = v.IsNull() ? std::string() : value_text(v);
        for (std::size_t j = 0; j < values.size(); ++j)
          if (values[j] == text)
            fail(ctx, v, where + " repeats " + key + "[" + std::to_string(j) + "] (" + (text.empty() ? "~" : text) +
                             "); each value once");
        std::vector<std::string> a = set_assignments;
        for (const std::string& x : assignment(key, text)) a.push_back(x);
        std::string error;
        if (build(a, error).empty()) fail(ctx, v, where + " = " + (text.empty() ? "~" : text) + refuses + error);
        values.push_back(text);
      }
    }
  }
  // The command line's --set, after the file's: it replaces the file's value of a key it sets,
  // and narrows a varied key to the one value it gives.
  for (const std::string& a : extra_set) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) throw ScenarioError("--set " + a + ": expected KEY=VALUE");
    const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
    if (const auto v = std::find(sw.vary_keys.begin(), sw.vary_keys.end(), key); v != sw.vary_keys.end()) {
      const bool base_value = value == "~" || value == "null" || value.empty();
      std::vector<std::string> with = set_assignments;
      if (!base_value) with.push_back(a);
      std::string error;
      if (build(with, error).empty()) throw ScenarioError("--set " + a + refuses + error);
      sw.vary_values[static_cast<std::size_t>(v - sw.vary_keys.begin())] = {base_value ? std::string() : value};
      continue;
    }
    std::string error;
    if (build({a}, error).empty()) throw ScenarioError("--set " + a + refuses + error);
    const auto same = std::find_if(sw.set.begin(), sw.set.end(), [&](const auto& kv) { return kv.first == key; });
    if (same != sw.set.end()) same->second = value;
    else sw.set.push_back({key, value});
    set_assignments.push_back(a);
  }
  if (!extra_set.empty()) {
    std::string error;
    if (build(set_assignments, error).empty())
      throw ScenarioError(file.string() + ": set: and --set together" + refuses + error);
  }
  for (std::size_t k = 0; k < sw.vary_keys.size(); ++k)
    if (!is_replicate_key(sw.vary_keys[k])) sw.group_keys.push_back(k);

  // The Cartesian product, the last key fastest.
  const std::vector<std::string> names = short_names(sw.vary_keys);
  std::size_t count = 1;
  for (const auto& v : sw.vary_values) count *= v.size();
  std::map<std::string, std::size_t> ids;
  for (std::size_t index = 0; index < count; ++index) {
    SweepRun r;
    r.index = index;
    r.assignments = set_assignments;
    std::size_t rest = index;
    std::vector<std::size_t> position(sw.vary_keys.size());
    for (std::size_t k = sw.vary_keys.size(); k-- > 0;) {
      position[k] = rest % sw.vary_values[k].size();
      rest /= sw.vary_values[k].size();
    }
    for (std::size_t k = 0; k < sw.vary_keys.size(); ++k) {
      const std::string& v = sw.vary_values[k][position[k]];
      r.values.push_back(v);
      for (const std::string& x : assignment(sw.vary_keys[k], v)) r.assignments.push_back(x);
      r.id += (r.id.empty() ? "" : "_") + names[k] + "=" + (v.empty() ? "base" : id_value(v, position[k]));
    }
    if (r.id.empty()) r.id = "base";
    if (auto [it, fresh] = ids.emplace(r.id, index); !fresh)
      throw ScenarioError(file.string() + ": vary: runs " + std::to_string(it->second) + " and " +
                          std::to_string(index) + " would both be named " + r.id +
                          " (values that differ only in characters a folder name cannot hold); give distinct values");
    std::string error;
    r.scenario_text = build(r.assignments, error);
    if (r.scenario_text.empty())
      throw ScenarioError(file.string() + ": vary: run " + r.id + ", the values together" + refuses + error);
    std::string header = "# run " + r.id + " of a thermodem sweep: the base scenario";
    for (std::size_t k = 0; k < r.assignments.size(); ++k) header += (k ? ", " : " with ") + r.assignments[k];
    r.scenario_text = header + "\n" + r.scenario_text;
    sw.runs.push_back(std::move(r));
  }
  return sw;
}

}  // namespace dem
