// modelDescription.xml of both FMUs checked against the rules of the standard and the one
// variable table, and the FMU unzipped outside the build tree (its bundled scenario, Debian
// libraries only).
#include "fmi/fmi_support.hpp"
#include "master/fmu_archive.hpp"
#include "support/cli.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper_outputs.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {
std::map<std::string, std::string> attributes(const pugi::xml_node& n) {
  std::map<std::string, std::string> a;
  for (const pugi::xml_attribute& x : n.attributes()) a[x.name()] = x.value();
  return a;
}

struct Var {
  std::string name, causality, variability, initial, type, unit;
  bool has_start = false;
  std::string start;
  std::string min, max;  // "" when not declared
  std::uint32_t vr = 0;
};

// The rules of FMI 2.0 section 2.2.7 / FMI 3.0 section 2.4.7 this FMU's kinds of variables
// touch: unique names and value references, allowed causality x variability, initial
// attributes consistent with start, units declared, outputs listed in ModelStructure.
std::vector<Var> check_model_description(const fs::path& xml, int version) {
  pugi::xml_document doc;
  REQUIRE(doc.load_file(xml.c_str()));
  const pugi::xml_node root = doc.child("fmiModelDescription");
  REQUIRE(root);
  CHECK(std::string(root.attribute("fmiVersion").value()) == (version == 2 ? "2.0" : "3.0"));
  const pugi::xml_node cs = root.child("CoSimulation");
  REQUIRE(cs);
  CHECK(std::string(cs.attribute("modelIdentifier").value()) == "thermodem");
  CHECK(std::string(cs.attribute(version == 2 ? "canGetAndSetFMUstate" : "canGetAndSetFMUState").value()) == "true");
  CHECK(std::string(cs.attribute(version == 2 ? "canSerializeFMUstate" : "canSerializeFMUState").value()) == "true");
  CHECK(std::string(cs.attribute("canHandleVariableCommunicationStepSize").value()) == "true");
  CHECK(std::string(cs.attribute("canBeInstantiatedOnlyOncePerProcess").value()) == "false");
  const pugi::xml_node exp = root.child("DefaultExperiment");
  REQUIRE(exp);
  CHECK(exp.attribute("stopTime").as_double() > exp.attribute("startTime").as_double());
  CHECK(exp.attribute("stepSize").as_double() > 0);
  std::set<std::string> units;
  for (const pugi::xml_node u : root.child("UnitDefinitions").children("Unit")) {
    CHECK(units.insert(u.attribute("name").value()).second);
    CHECK(u.child("BaseUnit"));
  }
  std::set<std::string> categories;
  for (const pugi::xml_node c : root.child("LogCategories").children("Category")) categories.insert(c.attribute("name").value());
  CHECK(categories.count("logStatusError") == 1);
  CHECK(categories.count("logAll") == 1);

  std::vector<Var> vars;
  for (const pugi::xml_node n : root.child("ModelVariables").children()) {
    Var v;
    auto a = attributes(n);
    pugi::xml_node typed = n;
    if (version == 2) {
      REQUIRE(std::string(n.name()) == "ScalarVariable");
      typed = n.first_child();
      v.type = typed.name();
      if (typed.attribute("start")) v.has_start = true, v.start = typed.attribute("start").value();
    } else {
      v.type = n.name();
      if (n.attribute("start")) v.has_start = true, v.start = n.attribute("start").value();
      if (n.child("Start")) v.has_start = true, v.start = n.child("Start").attribute("value").value();
    }
    v.name = a["name"];
    REQUIRE(a.count("valueReference") == 1);
    v.vr = static_cast<std::uint32_t>(std::stoul(a["valueReference"]));
    v.causality = a.count("causality") ? a["causality"] : "local";
    v.variability = a.count("variability") ? a["variability"] : "continuous";
    v.initial = a["initial"];
    v.unit = typed.attribute("unit").value();
    v.min = typed.attribute("min").value();
    v.max = typed.attribute("max").value();
    vars.push_back(v);
  }
  REQUIRE(vars.size() >= 20);
  std::set<std::uint32_t> vrs;
  std::set<std::string> names;
  for (const Var& v : vars) {
    INFO(v.name);
    CHECK(vrs.insert(v.vr).second);    // unique value references (all variables are of one base
    CHECK(names.insert(v.name).second);  // type each, so even across types)
    const bool real = v.type == "Real" || v.type == "Float64";
    CHECK((real || v.type == "Integer" || v.type == "Int32" || v.type == "String"));
    if (v.causality == "parameter") {
      CHECK((v.variability == "fixed" || v.variability == "tunable"));
      CHECK((v.initial.empty() || v.initial == "exact"));
      CHECK(v.has_start);
    } else if (v.causality == "input") {
      CHECK((v.variability == "continuous" || v.variability == "discrete"));
      if (version == 2) CHECK(v.initial.empty());  // FMI 2: no initial on inputs
      else CHECK((v.initial.empty() || v.initial == "exact"));
      CHECK(v.has_start);
    } else {
      REQUIRE(v.causality == "output");
      CHECK((v.variability == "continuous" || v.variability == "discrete" || v.variability == "constant"));
      CHECK((v.initial.empty() || v.initial == "calculated" || v.initial == "exact"));
      if (v.initial == "calculated") CHECK(!v.has_start);  // calculated: no start
      if (v.initial == "exact") CHECK(v.has_start);
    }
    if (!real) CHECK(v.variability != "continuous");  // only reals may be continuous
    if (!v.unit.empty()) CHECK(units.count(v.unit) == 1);  // units declared
    if (real && v.causality != "parameter") CHECK(!v.unit.empty());
  }
  // ModelStructure: exactly the outputs, and the initial unknowns are calculated outputs.
  std::set<std::uint32_t> outputs, listed, initial;
  for (const Var& v : vars)
    if (v.causality == "output") outputs.insert(v.vr);
  const pugi::xml_node ms = root.child("ModelStructure");
  if (version == 2) {
    for (const pugi::xml_node u : ms.child("Outputs").children("Unknown")) listed.insert(vars.at(u.attribute("index").as_uint() - 1).vr);
    for (const pugi::xml_node u : ms.child("InitialUnknowns").children("Unknown")) {
      const Var& v = vars.at(u.attribute("index").as_uint() - 1);
      CHECK((v.causality == "output" && v.initial == "calculated"));
      initial.insert(v.vr);
    }
  } else {
    for (const pugi::xml_node u : ms.children("Output")) listed.insert(u.attribute("valueReference").as_uint());
    for (const pugi::xml_node u : ms.children("InitialUnknown")) initial.insert(u.attribute("valueReference").as_uint());
  }
  CHECK(listed == outputs);
  for (const Var& v : vars)
    if (v.causality == "output" && v.initial == "calculated") CHECK(initial.count(v.vr) == 1);
  return vars;
}

}  // namespace

TEST_CASE("modelDescription.xml of both FMUs follows the FMI rules and comes from one table", "[fmi]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-md");
  fmi_master::unzip(kFmu2, dir / "fmi2");
  fmi_master::unzip(kFmu3, dir / "fmi3");
  const auto v2 = check_model_description(dir / "fmi2" / "modelDescription.xml", 2);
  const auto v3 = check_model_description(dir / "fmi3" / "modelDescription.xml", 3);
  REQUIRE(v2.size() == v3.size());
  for (std::size_t k = 0; k < v2.size(); ++k) {
    CHECK(v2[k].name == v3[k].name);
    CHECK(v2[k].vr == v3[k].vr);
    CHECK(v2[k].causality == v3[k].causality);
    CHECK(v2[k].unit == v3[k].unit);
    CHECK(v2[k].start == v3[k].start);
    CHECK(v2[k].min == v3[k].min);
    CHECK(v2[k].max == v3[k].max);
  }
  for (const char* n : {"T", "eps_xx_imposed", "eps_yy_imposed", "eps_zz_imposed", "boundary", "scenario", "seed",
                        "max_dT_per_iteration", "relaxation", "relax_sigma_tolerance", "relax_eps_tolerance",
                        "relax_max_iterations", "threads", "sigma_xx",
                        "sigma_yy", "sigma_zz", "eps_xx", "eps_yy", "eps_zz", "broken_bonds", "bonds", "damage",
                        "crack_area_density", "softening_bonds", "dissipated_crack_area_density"}) {
    bool found = false;
    for (const Var& v : v2) found = found || v.name == n;
    CHECK(found);
  }
  // The outputs are the stepper's output table (stepper/stepper_outputs.hpp), in its order, with
  // its units and kinds.
  std::vector<const Var*> outputs;
  for (const Var& v : v2)
    if (v.causality == "output") outputs.push_back(&v);
  REQUIRE(outputs.size() == dem::stepper_output_specs().size());
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const dem::StepperOutputSpec& spec = dem::stepper_output_specs()[k];
    CHECK(outputs[k]->name == spec.name);
    CHECK(outputs[k]->unit == spec.unit);
    CHECK(outputs[k]->type == std::string(dem::output_kind_name(spec.kind)));
  }
  const auto it = std::find_if(v2.begin(), v2.end(), [](const Var& v) { return v.name == "T"; });
  CHECK(it->unit == "K");
  CHECK(it->start == "723.15");
  // The stepper parameters start at the stepper's (and a schedule stage's) defaults.
  auto start_of = [&](const char* name) {
    const auto v = std::find_if(v2.begin(), v2.end(), [&](const Var& x) { return x.name == name; });
    REQUIRE(v != v2.end());
    return v->start;
  };
  const dem::StepperSettings defaults;
  CHECK(std::stod(start_of("max_dT_per_iteration")) == defaults.max_dT_per_iteration_K);
  CHECK(start_of("relaxation") == dem::relaxation_name(defaults.relaxation));
  CHECK(std::stod(start_of("relax_sigma_tolerance")) == defaults.relax_sigma_tolerance_Pa);
  CHECK(std::stod(start_of("relax_eps_tolerance")) == defaults.relax_eps_tolerance);
  CHECK(std::stoull(start_of("relax_max_iterations")) == defaults.relax_max_iterations);
  CHECK(std::stoi(start_of("threads")) == dem::EngineSettings{}.threads);  // the engine's, the CLI's and Python's
  CHECK(std::find_if(v2.begin(), v2.end(), [](const Var& v) { return v.vr == 14; }) == v2.end());  // retired
  // Their declared ranges are the stepper's (stepper/stepper_settings.hpp), and the FMU keeps
  // them: the declared min is accepted, the value below it refused with the reason logged.
  auto fmu = Fmu::open(kFmu2);
  auto in = fmu->instantiate("ranges");
  for (const dem::StepperSettingSpec& spec : dem::stepper_setting_specs()) {
    INFO(spec.fmu_name);
    const auto v = std::find_if(v2.begin(), v2.end(), [&](const Var& x) { return x.name == spec.fmu_name; });
    REQUIRE(v != v2.end());
    REQUIRE(!v->min.empty());
    const double min = std::stod(v->min);
    CHECK(dem::range_error(spec, min).empty());
    CHECK(!dem::range_error(spec, spec.lower_open ? spec.lower : std::nextafter(spec.lower, -HUGE_VAL)).empty());
    CHECK(v->max.empty() == !std::isfinite(spec.upper));
    const std::uint32_t vr = v->vr;
    if (v->type == "Real") {
      CHECK(in->set_real(vr, min) == kOK);
      CHECK(in->set_real(vr, spec.lower) == kError);
      CHECK(logged(*in, std::string(spec.fmu_name) + " must be > 0"));
    } else {
      CHECK(in->set_integer(vr, static_cast<std::int32_t>(min)) == kOK);
      CHECK(in->set_integer(vr, static_cast<std::int32_t>(min) - 1) == kError);
      CHECK(logged(*in, std::string(spec.fmu_name) + " must be >= 0"));
    }
  }
  for (const char* sub : {"fmi2/binaries/linux64/thermodem.so", "fmi3/binaries/x86_64-linux/thermodem.so",
                          "fmi2/resources/scenario.yaml", "fmi2/resources/sample.h5", "fmi3/resources/sample.h5",
                          "fmi2/documentation/index.html", "fmi3/documentation/index.html"})
    CHECK(fs::is_regular_file(dir / sub));
}

TEST_CASE("FMU unzipped outside the build tree runs its bundled scenario and links Debian libraries only", "[fmi]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-outside");
  std::set<std::string> libraries;
  for (const fs::path& file : {kFmu2, kFmu3}) {
    const fs::path copy = dir / file.filename();
    fs::copy_file(file, copy);
    const fs::path unpacked = dir / (file.stem().string() + "-unpacked");
    fmi_master::unzip(copy, unpacked);
    auto fmu = Fmu::open_folder(unpacked);
    auto in = fmu->instantiate("outside");  // every parameter at its start value: resources/scenario.yaml
    REQUIRE(in->enter_initialization(0.0, 8600.0) == kOK);
    REQUIRE(in->exit_initialization() == kOK);
    std::int32_t bonds = 0;
    REQUIRE(in->get_integer(vr_of(*fmu, "bonds"), bonds) == kOK);
    CHECK(bonds > 10000);  // the 2,000-element bundled sample
    REQUIRE(in->set_real(vr_of(*fmu, "T"), 722.65) == kOK);
    REQUIRE(in->do_step(0.0, 10.0) == kOK);
    double T = 0;
    REQUIRE(in->get_real(vr_of(*fmu, "T_sample"), T) == kOK);
    CHECK(T == 722.65);
    REQUIRE(in->terminate() == kOK);

    // No path into the build or source tree inside the binary (a sanitizer build has them: its
    // debug information and ASan's descriptions of globals name the source files; so has a
    // coverage build: the paths of its .gcda files).
#if !defined(THERMODEM_SANITIZED) && !defined(THERMODEM_COVERAGE_BUILD)
    const std::string so = dem::testing::slurp(fmu->binary());
    CHECK(so.find(THERMODEM_BUILD_DIR) == std::string::npos);
    CHECK(so.find(THERMODEM_SOURCE_DIR "/") == std::string::npos);
#endif

    // ldd: every library resolved, none from the build tree or /usr/local.
    const std::string cmd = "ldd '" + fmu->binary().string() + "'";
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char line[1024];
    while (std::fgets(line, sizeof line, p)) {
      const std::string l = line;
      INFO(l);
      CHECK(l.find("not found") == std::string::npos);
      const auto arrow = l.find("=> ");
      if (arrow == std::string::npos) continue;
      const std::string path = l.substr(arrow + 3, l.find(" (", arrow) - arrow - 3);
      CHECK(path.rfind("/work", 0) != 0);
      CHECK(path.find("/local/") == std::string::npos);
      libraries.insert(path);
    }
    pclose(p);
  }
  // Each library belongs to an installed Debian package (the packages tools/install-deps.sh
  // installs and their dependencies): one dpkg -S over every library, its /usr twin (merged
  // /usr) and its resolved path.
  CHECK(libraries.size() > 5);
  std::string query = "dpkg -S";
  std::map<std::string, std::vector<std::string>> candidates;
  for (const std::string& lib : libraries) {
    std::vector<std::string> c{lib, fs::canonical(lib).string()};
    if (lib.rfind("/lib", 0) == 0) c.push_back("/usr" + lib);
    for (const std::string& x : c) query += " '" + x + "'";
    candidates[lib] = c;
  }
  FILE* p = popen((query + " 2>/dev/null").c_str(), "r");
  REQUIRE(p);
  std::set<std::string> owned;
  char line[2048];
  while (std::fgets(line, sizeof line, p)) {
    std::string l = line;
    const auto colon = l.find(": ");
    if (colon == std::string::npos) continue;
    l = l.substr(colon + 2);
    while (!l.empty() && (l.back() == '\n' || l.back() == ' ')) l.pop_back();
    owned.insert(l);
  }
  pclose(p);
  for (const auto& [lib, c] : candidates) {
    INFO(lib);
    CHECK(std::any_of(c.begin(), c.end(), [&](const std::string& x) { return owned.count(x) > 0; }));
  }
}
