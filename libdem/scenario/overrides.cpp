#include "thermodem/scenario/overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <charconv>
#include <system_error>

namespace dem {
namespace {

// One step of a key path: a map key, or a list index.
struct Step {
  std::string key;
  long index = -1;
};

std::vector<Step> split_path(const std::string& path, const std::string& where) {
  std::vector<Step> steps;
  std::size_t k = 0;
  while (k < path.size()) {
    if (path[k] == '.') {
      ++k;
      continue;
    }
    if (path[k] == '[') {
      const std::size_t close = path.find(']', k);
      const std::string digits = close == std::string::npos ? "" : path.substr(k + 1, close - k - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw ScenarioError(where + ": bad list index in '" + path + "', expected [N]");
      long index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec != std::errc() || end != digits.data() + digits.size())
        throw ScenarioError(where + ": list index [" + digits + "] in '" + path + "' is too large");
      steps.push_back({"", index});
      k = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", k);
    steps.push_back({path.substr(k, end - k), -1});
    k = end == std::string::npos ? path.size() : end;
  }
  if (steps.empty()) throw ScenarioError(where + ": empty key");
  return steps;
}

}  // namespace

std::string apply_overrides(const std::string& yaml_text, const std::vector<std::string>& assignments,
                            const std::string& origin) {
  if (assignments.empty()) return yaml_text;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": YAML syntax error: " + e.what());
  }
  for (const std::string& a : assignments) {
    const std::string where = origin + ": override '" + a + "'";
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos) throw ScenarioError(where + ": expected KEY=VALUE");
    YAML::Node value;
    try {
      value = YAML::Load(a.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ScenarioError(where + ": the value is not valid YAML: " + e.what());
    }
    const std::vector<Step> steps = split_path(a.substr(0, eq), where);
    // yaml-cpp nodes are handles: walk down by reassigning, creating maps as needed.
    YAML::Node node = root;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const bool last = s + 1 == steps.size();
      if (steps[s].index >= 0) {
        if (!node.IsSequence() || steps[s].index >= static_cast<long>(node.size()))
          throw ScenarioError(where + ": no list element [" + std::to_string(steps[s].index) + "]");
        if (last) node[steps[s].index] = value;
        else node.reset(node[steps[s].index]);
      } else {
        if (!node.IsMap() && !node.IsNull())
          throw ScenarioError(where + ": '" + steps[s].key + "' is not under a map");
        if (last) {
          node[steps[s].key] = value;
        } else {
          // A section the path names but the text lacks is created (a map, or a list before an
          // index), so that its key is then validated by the reader as any other.
          if (!node[steps[s].key].IsDefined())
            node[steps[s].key] = YAML::Node(steps[s + 1].index >= 0 ? YAML::NodeType::Sequence : YAML::NodeType::Map);
          node.reset(node[steps[s].key]);
        }
      }
    }
  }
  YAML::Emitter out;
  out << root;
  return std::string("# with overrides applied\n") + out.c_str() + "\n";
}

}  // namespace dem
