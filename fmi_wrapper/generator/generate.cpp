// Writes the FMU's modelDescription.xml (FMI 2.0 or 3.0) and documentation/index.html from
// the one variable table (fmu/variables.hpp). Run at build time by CMake.
// Usage: thermodem_fmu_gen {fmi2|fmi3|doc} OUTPUT
#include "fmu/variables.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

using namespace thermodem::fmu;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

const char* causality(Causality c) {
  return c == Causality::parameter ? "parameter" : c == Causality::input ? "input" : "output";
}
const char* variability(Variability v) {
  return v == Variability::fixed ? "fixed" : v == Variability::discrete ? "discrete" : "continuous";
}
const char* initial(Initial i) { return i == Initial::exact ? "exact" : i == Initial::calculated ? "calculated" : ""; }

constexpr const char* kDescription =
    "Discrete-element sample (bonded spheres, cohesive beams) of a two-phase brittle material: temperature (and "
    "optionally macroscopic strains) in, macroscopic stresses, strains and cracked bonds out";

// The declared range of a variable, if it has one.
void range(std::ostream& o, const Variable& v) {
  if (!v.min.empty()) o << " min=\"" << v.min << "\"";
  if (!v.max.empty()) o << " max=\"" << v.max << "\"";
}

void units_and_categories(std::ostream& o) {
  o << "  <UnitDefinitions>\n";
  for (const UnitDefinition& u : units()) {
    o << "    <Unit name=\"" << u.name << "\">";
    std::ostringstream b;
    if (u.kg) b << " kg=\"" << u.kg << "\"";
    if (u.m) b << " m=\"" << u.m << "\"";
    if (u.s) b << " s=\"" << u.s << "\"";
    if (u.K) b << " K=\"" << u.K << "\"";
    o << "<BaseUnit" << b.str() << "/></Unit>\n";
  }
  o << "  </UnitDefinitions>\n";
  o << "  <LogCategories>\n";
  const char* what[] = {"errors (always reported)", "warnings (always reported)",
                        "lifecycle: instantiation, initialization, sample build, state restore, terminate",
                        "everything, including every doStep"};
  for (std::size_t k = 0; k < log_categories().size(); ++k)
    o << "    <Category name=\"" << log_categories()[k] << "\" description=\"" << what[k] << "\"/>\n";
  o << "  </LogCategories>\n";
  o << "  <DefaultExperiment startTime=\"" << kDefaultStart << "\" stopTime=\"" << kDefaultStop << "\" stepSize=\""
    << kDefaultStep << "\"/>\n";
}

void header(std::ostream& o, const char* version, const char* token_attribute) {
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<fmiModelDescription fmiVersion=\"" << version << "\" modelName=\"" << kModelName << "\" "
    << token_attribute << "=\"" << instantiation_token() << "\"\n"
    << "  description=\"" << esc(kDescription) << "\"\n"
    << "  generationTool=\"thermodem " THERMODEM_VERSION "\" variableNamingConvention=\"flat\"";
}

void fmi2(std::ostream& o) {
  header(o, "2.0", "guid");
  o << " numberOfEventIndicators=\"0\">\n";
  o << "  <CoSimulation modelIdentifier=\"" << kModelIdentifier
    << "\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\"\n"
       "    canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"\n"
       "    canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\"\n"
       "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>\n";
  units_and_categories(o);
  o << "  <ModelVariables>\n";
  int index = 0;
  for (const Variable& v : variables()) {
    ++index;
    o << "    <!-- index " << index << " -->\n";
    o << "    <ScalarVariable name=\"" << v.name << "\" valueReference=\"" << v.vr << "\" description=\""
      << esc(v.description) << "\"\n      causality=\"" << causality(v.causality) << "\" variability=\""
      << variability(v.variability) << "\"";
    if (v.initial != Initial::none) o << " initial=\"" << initial(v.initial) << "\"";
    o << ">\n      <" << (v.type == Type::real ? "Real" : v.type == Type::integer ? "Integer" : "String");
    if (*v.unit) o << " unit=\"" << v.unit << "\"";
    range(o, v);
    if (!v.start.empty()) o << " start=\"" << esc(v.start) << "\"";
    o << "/>\n    </ScalarVariable>\n";
  }
  o << "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n";
  index = 0;
  for (const Variable& v : variables()) {
    ++index;
    if (v.causality == Causality::output) o << "      <Unknown index=\"" << index << "\"/>\n";
  }
  o << "    </Outputs>\n    <InitialUnknowns>\n";
  index = 0;
  for (const Variable& v : variables()) {
    ++index;
    if (v.causality == Causality::output && v.initial == Initial::calculated)
      o << "      <Unknown index=\"" << index << "\"/>\n";
  }
  o << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
}

void fmi3(std::ostream& o) {
  header(o, "3.0", "instantiationToken");
  o << ">\n";
  o << "  <CoSimulation modelIdentifier=\"" << kModelIdentifier
    << "\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\"\n"
       "    canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\"\n"
       "    providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" maxOutputDerivativeOrder=\"0\"\n"
       "    hasEventMode=\"false\" providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\"/>\n";
  units_and_categories(o);
  o << "  <ModelVariables>\n";
  for (const Variable& v : variables()) {
    const char* element = v.type == Type::real ? "Float64" : v.type == Type::integer ? "Int32" : "String";
    o << "    <" << element << " name=\"" << v.name << "\" valueReference=\"" << v.vr << "\" description=\""
      << esc(v.description) << "\"\n      causality=\"" << causality(v.causality) << "\" variability=\""
      << variability(v.variability) << "\"";
    if (v.initial != Initial::none) o << " initial=\"" << initial(v.initial) << "\"";
    if (*v.unit) o << " unit=\"" << v.unit << "\"";
    if (v.type == Type::string) {
      o << ">\n      <Start value=\"" << esc(v.start) << "\"/>\n    </String>\n";
    } else {
      range(o, v);
      if (!v.start.empty()) o << " start=\"" << esc(v.start) << "\"";
      o << "/>\n";
    }
  }
  o << "  </ModelVariables>\n  <ModelStructure>\n";
  for (const Variable& v : variables())
    if (v.causality == Causality::output) o << "    <Output valueReference=\"" << v.vr << "\"/>\n";
  for (const Variable& v : variables())
    if (v.causality == Causality::output && v.initial == Initial::calculated)
      o << "    <InitialUnknown valueReference=\"" << v.vr << "\"/>\n";
  o << "  </ModelStructure>\n</fmiModelDescription>\n";
}

void doc(std::ostream& o) {
  o << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>thermodem FMU</title></head><body>\n"
    << "<h1>thermodem FMU (FMI 2.0 and 3.0 Co-Simulation)</h1>\n<p>" << esc(kDescription) << ".</p>\n"
    << "<p>Each <code>doStep(t, h)</code> goes on ramping the sample's temperature toward the input <code>T</code> "
       "in increments of <code>max_dT_per_iteration</code> per DEM iteration (the ramp continues across steps, so "
       "a schedule costs the same iterations however it is cut into steps), then relaxes as "
       "<code>relaxation</code> says: <code>none</code> never (the outputs along the ramp), <code>hold</code> only "
       "in a step that holds <code>T</code>, <code>every_step</code> after every ramp; relaxing stops when "
       "<code>sigma_*</code> and <code>eps_*</code> change per iteration by no more than "
       "<code>relax_sigma_tolerance</code> and <code>relax_eps_tolerance</code> (at most "
       "<code>relax_max_iterations</code>). <code>h</code> only advances the master time. The scenario (sample, materials, integrator) is "
       "<code>resources/scenario.yaml</code> with the prebuilt sample <code>resources/sample.h5</code> unless the "
       "<code>scenario</code> parameter names another file. FMU states (get/set/serialize) hold the whole "
       "sample and continue bit-identically, also in another process.</p>\n"
    << "<table border=\"1\" cellpadding=\"3\"><tr><th>name</th><th>value reference</th><th>causality</th>"
       "<th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n";
  for (const Variable& v : variables())
    o << "<tr><td><code>" << v.name << "</code></td><td>" << v.vr << "</td><td>" << causality(v.causality)
      << "</td><td>" << variability(v.variability) << "</td><td>"
      << (v.type == Type::real ? "Real" : v.type == Type::integer ? "Integer" : "String") << "</td><td>" << v.unit
      << "</td><td>" << esc(v.start) << "</td><td>" << esc(v.description) << "</td></tr>\n";
  o << "</table>\n<p>Generated by thermodem " THERMODEM_VERSION " from the FMU's variable table.</p>\n</body></html>\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: thermodem_fmu_gen {fmi2|fmi3|doc} OUTPUT\n";
    return 2;
  }
  const std::string what = argv[1];
  std::ostringstream o;
  if (what == "fmi2") fmi2(o);
  else if (what == "fmi3") fmi3(o);
  else if (what == "doc") doc(o);
  else {
    std::cerr << "thermodem_fmu_gen: unknown kind '" << what << "'\n";
    return 2;
  }
  std::ofstream f(argv[2], std::ios::binary);
  f << o.str();
  if (!f) {
    std::cerr << "thermodem_fmu_gen: cannot write " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
