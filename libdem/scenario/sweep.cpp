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

// Reads one sweep file: the base scenario, `set:`, `vary:`, the command line's --set, then the
// runs; every override is applied to the base and the result validated as it is read.
class SweepReader {
 public:
  explicit SweepReader(const fs::path& file) : ctx_{file.string(), {}} { sw_.file = file; }

  Sweep read(const std::vector<std::string>& extra_set) {
    const fs::path& file = sw_.file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw ScenarioError(file.string() + ": sweep file not found");
    YAML::Node root;
    try {
      root = YAML::LoadFile(file.string());
    } catch (const YAML::Exception& e) {
      throw ScenarioError(file.string() + ": YAML syntax error: " + e.what());
    }
    const Map top(ctx_, Field{root, ""}, {"scenario", "set", "vary"}, /*null_is_empty=*/false);
    read_base(top.required("scenario"));
    if (auto f = top.optional("set")) read_set(*f);
    if (auto f = top.optional("vary")) read_vary(*f);
    apply_extra_set(extra_set);
    for (std::size_t k = 0; k < sw_.vary_keys.size(); ++k)
      if (!is_replicate_key(sw_.vary_keys[k])) sw_.group_keys.push_back(k);
    expand();
    return std::move(sw_);
  }

 private:
  // The base scenario, relative to the sweep file, valid on its own.
  void read_base(const Field& scenario_field) {
    std::error_code ec;
    given_ = read_string(ctx_, scenario_field);
    sw_.scenario_file = given_.is_absolute() ? given_ : sw_.file.parent_path() / given_;
    if (!fs::is_regular_file(sw_.scenario_file, ec))
      fail(ctx_, scenario_field.node, "scenario must name a scenario file, got " + describe(scenario_field.node) +
                                          " (not found: " + sw_.scenario_file.string() + ")");
    base_ = read_text_file(sw_.scenario_file);
    origin_ = sw_.scenario_file.string();
    base_dir_ = sw_.scenario_file.parent_path();
    try {
      parse_scenario(base_, origin_, base_dir_);
    } catch (const ScenarioError& e) {
      fail(ctx_, scenario_field.node, "scenario " + given_.string() + " is not a valid scenario: " + e.what());
    }
    refuses_ = ": the base scenario " + given_.string() + " does not take it: ";
  }

  // Applies `assignments` to the base and validates the result; the text, or the reader's
  // message without its origin and line (those of the overridden text, not of a file).
  std::string build(const std::vector<std::string>& assignments, std::string& error) const {
    try {
      std::string text = apply_overrides(base_, assignments, origin_);
      parse_scenario(text, origin_, base_dir_);
      return text;
    } catch (const ScenarioError& e) {
      error = e.what();
      if (error.rfind(origin_ + ": ", 0) == 0) error = error.substr(origin_.size() + 2);
      if (const std::size_t at = error.rfind(" (line "); at != std::string::npos && error.back() == ')')
        error = error.substr(0, at);
      return std::string();
    }
  }

  void read_set(const Field& f) {
    for (const auto& [key, value] : override_entries(ctx_, f)) {
      if (value.node.IsNull()) fail(ctx_, value.node, value.path + " has no value; expected the value to set");
      sw_.set.push_back({key, value_text(value.node)});
      const std::string a = key + "=" + sw_.set.back().second;
      std::string error;
      if (build({a}, error).empty())
        fail(ctx_, value.node, value.path + " = " + sw_.set.back().second + refuses_ + error);
      set_assignments_.push_back(a);
      set_keys_.insert(key);
    }
    std::string error;
    if (build(set_assignments_, error).empty())
      fail(ctx_, f.node, f.path + ": the overrides together" + refuses_ + error);
  }

  void read_vary(const Field& f) {
    for (const auto& [key, list] : override_entries(ctx_, f)) {
      if (set_keys_.count(key)) fail(ctx_, list.node, list.path + " is also set; a key is either set or varied");
      if (!list.node.IsSequence() || list.node.size() == 0)
        fail(ctx_, list.node, list.path + " must be a non-empty list of values, got " +
                                  (list.node.IsSequence() ? std::string("an empty list") : describe(list.node)));
      sw_.vary_keys.push_back(key);
      std::vector<std::string>& values = sw_.vary_values.emplace_back();
      for (std::size_t k = 0; k < list.node.size(); ++k) {
        const YAML::Node v = list.node[k];
        const std::string where = list.path + "[" + std::to_string(k) + "]";  // "vary: seed[2]"
        const std::string text = v.IsNull() ? std::string() : value_text(v);
        for (std::size_t j = 0; j < values.size(); ++j)
          if (values[j] == text)
            fail(ctx_, v, where + " repeats " + key + "[" + std::to_string(j) + "] (" + (text.empty() ? "~" : text) +
                              "); each value once");
        std::vector<std::string> a = set_assignments_;
        for (const std::string& x : assignment(key, text)) a.push_back(x);
        std::string error;
        if (build(a, error).empty()) fail(ctx_, v, where + " = " + (text.empty() ? "~" : text) + refuses_ + error);
        values.push_back(text);
      }
    }
  }

  // The command line's --set, after the file's: it replaces the file's value of a key it sets,
  // and narrows a varied key to the one value it gives.
  void apply_extra_set(const std::vector<std::string>& extra_set) {
    for (const std::string& a : extra_set) {
      const std::size_t eq = a.find('=');
      if (eq == std::string::npos || eq == 0) throw ScenarioError("--set " + a + ": expected KEY=VALUE");
      const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
      if (const auto v = std::find(sw_.vary_keys.begin(), sw_.vary_keys.end(), key); v != sw_.vary_keys.end()) {
        const bool base_value = value == "~" || value == "null" || value.empty();
        std::vector<std::string> with = set_assignments_;
        if (!base_value) with.push_back(a);
        std::string error;
        if (build(with, error).empty()) throw ScenarioError("--set " + a + refuses_ + error);
        sw_.vary_values[static_cast<std::size_t>(v - sw_.vary_keys.begin())] = {base_value ? std::string() : value};
        continue;
      }
      std::string error;
      if (build({a}, error).empty()) throw ScenarioError("--set " + a + refuses_ + error);
      const auto same = std::find_if(sw_.set.begin(), sw_.set.end(), [&](const auto& kv) { return kv.first == key; });
      if (same != sw_.set.end()) same->second = value;
      else sw_.set.push_back({key, value});
      set_assignments_.push_back(a);
    }
    if (!extra_set.empty()) {
      std::string error;
      if (build(set_assignments_, error).empty())
        throw ScenarioError(sw_.file.string() + ": set: and --set together" + refuses_ + error);
    }
  }

  // An assignment of a varied value; none for null, the base scenario's own value.
  static std::vector<std::string> assignment(const std::string& key, const std::string& text) {
    return text.empty() ? std::vector<std::string>{} : std::vector<std::string>{key + "=" + text};
  }

  // The runs: the Cartesian product of the varied values, the last key fastest.
  void expand() {
    const std::vector<std::string> names = short_names(sw_.vary_keys);
    std::size_t count = 1;
    for (const auto& v : sw_.vary_values) count *= v.size();
    std::map<std::string, std::size_t> ids;
    for (std::size_t index = 0; index < count; ++index) {
      SweepRun r;
      r.index = index;
      r.assignments = set_assignments_;
      std::size_t rest = index;
      std::vector<std::size_t> position(sw_.vary_keys.size());
      for (std::size_t k = sw_.vary_keys.size(); k-- > 0;) {
        position[k] = rest % sw_.vary_values[k].size();
        rest /= sw_.vary_values[k].size();
      }
      for (std::size_t k = 0; k < sw_.vary_keys.size(); ++k) {
        const std::string& v = sw_.vary_values[k][position[k]];
        r.values.push_back(v);
        for (const std::string& x : assignment(sw_.vary_keys[k], v)) r.assignments.push_back(x);
        r.id += (r.id.empty() ? "" : "_") + names[k] + "=" + (v.empty() ? "base" : id_value(v, position[k]));
      }
      if (r.id.empty()) r.id = "base";
      if (auto [it, fresh] = ids.emplace(r.id, index); !fresh)
        throw ScenarioError(sw_.file.string() + ": vary: runs " + std::to_string(it->second) + " and " +
                            std::to_string(index) + " would both be named " + r.id +
                            " (values that differ only in characters a folder name cannot hold); give distinct values");
      std::string error;
      r.scenario_text = build(r.assignments, error);
      if (r.scenario_text.empty())
        throw ScenarioError(sw_.file.string() + ": vary: run " + r.id + ", the values together" + refuses_ + error);
      std::string header = "# run " + r.id + " of a thermodem sweep: the base scenario";
      for (std::size_t k = 0; k < r.assignments.size(); ++k) header += (k ? ", " : " with ") + r.assignments[k];
      r.scenario_text = header + "\n" + r.scenario_text;
      sw_.runs.push_back(std::move(r));
    }
  }

  const Context ctx_;
  Sweep sw_;
  fs::path given_;       // the sweep file's `scenario:`
  std::string base_;     // the base scenario's text
  std::string origin_;   // its file, as messages name it
  fs::path base_dir_;    // its folder
  std::string refuses_;  // ": the base scenario X does not take it: "
  std::vector<std::string> set_assignments_;
  std::set<std::string> set_keys_;
};

}  // namespace

bool is_replicate_key(const std::string& key) {
  const auto parts = key_parts(key);
  return !parts.empty() && parts.back() == "seed";
}

Sweep read_sweep(const fs::path& file, const std::vector<std::string>& extra_set) {
  return SweepReader(file).read(extra_set);
}

}  // namespace dem
