#include "thermodem/scenario/input_files.hpp"

#include "thermodem/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

namespace dem {

std::string relocate_input_files(
    const std::string& yaml_text, const std::string& origin, const std::filesystem::path& base_dir,
    const std::function<std::string(const std::string& key, const std::filesystem::path& file)>& relocate) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": YAML syntax error: " + e.what());
  }
  if (!root.IsMap()) return yaml_text;
  bool changed = false;
  // Replaces map[key] when it is a file name (a scalar); yaml-cpp nodes are handles.
  auto visit = [&](YAML::Node map, const std::string& key, const std::string& path) {
    if (!map.IsMap() || !map[key] || !map[key].IsScalar()) return;
    const std::filesystem::path given = map[key].Scalar();
    map[key] = relocate(path, given.is_absolute() ? given : base_dir / given);
    changed = true;
  };
  if (YAML::Node materials = root["materials"]; materials.IsMap())
    for (auto kv : materials)
      if (kv.second.IsMap()) visit(kv.second, "file", "materials." + kv.first.as<std::string>() + ".file");
  if (YAML::Node sample = root["sample"]; sample.IsMap()) visit(sample, "load", "sample.load");
  if (YAML::Node stages = root["stages"]; stages.IsSequence())
    for (std::size_t k = 0; k < stages.size(); ++k)
      if (YAML::Node st = stages[k]; st.IsMap() && st["schedule"].IsMap())
        visit(st["schedule"], "file", "stages[" + std::to_string(k) + "].schedule.file");
  if (!changed) return yaml_text;
  // Keep the leading comment lines (a sweep run's header); the emitter drops comments.
  std::string header;
  for (std::size_t at = 0; at < yaml_text.size() && yaml_text[at] == '#';) {
    const std::size_t end = yaml_text.find('\n', at);
    header += yaml_text.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
    at = end == std::string::npos ? yaml_text.size() : end + 1;
  }
  YAML::Emitter out;
  out << root;
  return header + out.c_str() + "\n";
}

std::filesystem::path input_origin_file(const std::filesystem::path& copy) { return copy.string() + ".origin"; }

std::filesystem::path input_origin(const std::filesystem::path& file) {
  std::ifstream in(input_origin_file(file), std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) return {};
  return line;
}

}  // namespace dem
