#include "master/model_description.hpp"

#include "master/fmu_archive.hpp"

#include <pugixml.hpp>

#include <cstring>

namespace fmi_master {

const ModelVariable* ModelDescription::find(const std::string& name) const {
  for (const ModelVariable& v : variables)
    if (v.name == name) return &v;
  return nullptr;
}

namespace {

bool flag(const pugi::xml_node& n, const char* a) { return std::strcmp(n.attribute(a).as_string("false"), "true") == 0; }

std::optional<double> number(const pugi::xml_node& n, const char* a) {
  if (!n.attribute(a)) return std::nullopt;
  return n.attribute(a).as_double();
}

VarType type_of(const std::string& t) {
  if (t == "Real" || t == "Float64") return VarType::real;
  if (t == "Integer" || t == "Int32") return VarType::integer;
  if (t == "Boolean") return VarType::boolean;
  if (t == "String") return VarType::string;
  return VarType::other;
}

}  // namespace

ModelDescription read_model_description(const std::filesystem::path& xml) {
  pugi::xml_document doc;
  const pugi::xml_parse_result r = doc.load_file(xml.c_str());
  if (!r) throw MasterInputError(xml.string() + ": not readable XML: " + r.description());
  const pugi::xml_node root = doc.child("fmiModelDescription");
  if (!root) throw MasterInputError(xml.string() + ": no fmiModelDescription element");
  ModelDescription md;
  md.fmi_version_text = root.attribute("fmiVersion").as_string();
  if (md.fmi_version_text.rfind("2.", 0) == 0) md.fmi_version = 2;
  else if (md.fmi_version_text.rfind("3.", 0) == 0) md.fmi_version = 3;
  else throw MasterInputError(xml.string() + ": fmiVersion '" + md.fmi_version_text + "' is neither 2.x nor 3.x");
  md.model_name = root.attribute("modelName").as_string();
  md.token = root.attribute(md.fmi_version == 2 ? "guid" : "instantiationToken").as_string();
  if (const pugi::xml_node cs = root.child("CoSimulation")) {
    md.co_simulation = true;
    md.model_identifier = cs.attribute("modelIdentifier").as_string();
    md.can_handle_variable_step = flag(cs, "canHandleVariableCommunicationStepSize");
    md.can_get_and_set_state = flag(cs, md.fmi_version == 2 ? "canGetAndSetFMUstate" : "canGetAndSetFMUState");
    md.can_serialize_state = flag(cs, md.fmi_version == 2 ? "canSerializeFMUstate" : "canSerializeFMUState");
  }
  for (pugi::xml_node u : root.child("UnitDefinitions").children("Unit")) md.unit_names.push_back(u.attribute("name").as_string());
  for (pugi::xml_node c : root.child("LogCategories").children("Category"))
    md.log_categories.push_back(c.attribute("name").as_string());
  if (const pugi::xml_node e = root.child("DefaultExperiment")) {
    md.start_time = number(e, "startTime");
    md.stop_time = number(e, "stopTime");
    md.step_size = number(e, "stepSize");
  }
  const pugi::xml_node vars = root.child("ModelVariables");
  if (!vars) throw MasterInputError(xml.string() + ": no ModelVariables element");
  for (pugi::xml_node n : vars.children()) {
    if (n.type() != pugi::node_element) continue;
    ModelVariable v;
    pugi::xml_node typed = n;
    if (md.fmi_version == 2) {
      if (std::strcmp(n.name(), "ScalarVariable") != 0) continue;
      typed = n.first_child();
      while (typed && typed.type() != pugi::node_element) typed = typed.next_sibling();
      if (!typed) throw MasterInputError(xml.string() + ": variable '" + n.attribute("name").as_string() + "' has no type element");
      v.type_name = typed.name();
      if (typed.attribute("start")) v.start = typed.attribute("start").as_string();
    } else {
      v.type_name = n.name();
      if (n.attribute("start")) v.start = n.attribute("start").as_string();
      else if (n.child("Start")) v.start = n.child("Start").attribute("value").as_string();
    }
    v.type = type_of(v.type_name);
    v.name = n.attribute("name").as_string();
    if (!n.attribute("valueReference"))
      throw MasterInputError(xml.string() + ": variable '" + v.name + "' has no valueReference");
    v.vr = n.attribute("valueReference").as_uint();
    v.causality = n.attribute("causality").as_string("local");
    v.variability = n.attribute("variability").as_string(v.type == VarType::real ? "continuous" : "discrete");
    v.initial = n.attribute("initial").as_string();
    v.unit = typed.attribute("unit").as_string();
    v.description = n.attribute("description").as_string();
    md.variables.push_back(std::move(v));
  }
  const pugi::xml_node ms = root.child("ModelStructure");
  if (md.fmi_version == 2) {
    for (pugi::xml_node u : ms.child("Outputs").children("Unknown")) {
      const std::size_t index = u.attribute("index").as_uint();
      if (index < 1 || index > md.variables.size())
        throw MasterInputError(xml.string() + ": ModelStructure/Outputs index " + std::to_string(index) + " out of range");
      md.outputs.push_back(md.variables[index - 1].vr);
    }
    for (pugi::xml_node u : ms.child("InitialUnknowns").children("Unknown")) {
      const std::size_t index = u.attribute("index").as_uint();
      if (index < 1 || index > md.variables.size())
        throw MasterInputError(xml.string() + ": ModelStructure/InitialUnknowns index out of range");
      md.initial_unknowns.push_back(md.variables[index - 1].vr);
    }
  } else {
    for (pugi::xml_node u : ms.children("Output")) md.outputs.push_back(u.attribute("valueReference").as_uint());
    for (pugi::xml_node u : ms.children("InitialUnknown"))
      md.initial_unknowns.push_back(u.attribute("valueReference").as_uint());
  }
  return md;
}

}  // namespace fmi_master
