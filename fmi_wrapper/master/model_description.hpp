// What the master needs from an FMU's modelDescription.xml (FMI 2.0 or 3.0), read with pugixml.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fmi_master {

enum class VarType { real, integer, boolean, string, other };  // FMI 3: Float64, Int32, Boolean, String

struct ModelVariable {
  std::string name;
  std::uint32_t vr = 0;
  std::string causality = "local", variability = "continuous", initial;  // as written (defaults filled in)
  std::string type_name;  // XML element: Real, Integer, Float64, Int32, ...
  VarType type = VarType::other;
  std::string unit, description;
  std::optional<std::string> start;
};

struct ModelDescription {
  int fmi_version = 0;             // 2 or 3
  std::string fmi_version_text;    // fmiVersion attribute
  std::string model_name, token;   // guid / instantiationToken
  std::string model_identifier;    // of the CoSimulation element
  bool co_simulation = false;
  bool can_get_and_set_state = false, can_serialize_state = false;
  bool can_handle_variable_step = false;
  std::optional<double> start_time, stop_time, step_size;
  std::vector<std::string> unit_names, log_categories;
  std::vector<ModelVariable> variables;
  std::vector<std::uint32_t> outputs;          // value references of ModelStructure outputs
  std::vector<std::uint32_t> initial_unknowns; // value references

  const ModelVariable* find(const std::string& name) const;
};

// Throws MasterError naming the file and what is missing.
ModelDescription read_model_description(const std::filesystem::path& xml);

}  // namespace fmi_master
