// FMU states through dlopen: get/set, serialize into a fresh instance (no setup calls),
// damaged bytes; and modelDescription.xml checked against the rules of the standard.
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
#include <cstdlib>
#include <sstream>
#include <fstream>
#include <map>
#include <set>

using namespace fmi_test;
using fmi_master::kError;
using fmi_master::kOK;

namespace {

constexpr double kStep = 30.0;  // T(150 s) = 573.15 K = 300 C

void get_set_state(const fs::path& file) {
  auto fmu = Fmu::open(file);
  auto in = start(*fmu, "state");
  double t = 0;
  cool(*in, t, kStep, 150.0);
  double T = 0;
  REQUIRE(in->get_real(vr_of(*fmu, "T_sample"), T) == kOK);
  CHECK(T == Approx(573.15));
  void* s = nullptr;
  REQUIRE(in->get_state(&s) == kOK);
  REQUIRE(s != nullptr);
  const auto first = cool(*in, t, kStep);
  REQUIRE(in->set_state(s) == kOK);
  t = 150.0;
  const auto second = cool(*in, t, kStep);
  CHECK(first.size() == 10);
  CHECK(second == first);
  // The same handle again (GetFMUstate into an existing state overwrites it).
  REQUIRE(in->get_state(&s) == kOK);
  REQUIRE(in->set_state(s) == kOK);
  CHECK(read_outputs(*in, 430.0) == first.back());
  REQUIRE(in->free_state(&s) == kOK);
  CHECK(s == nullptr);
  REQUIRE(in->terminate() == kOK);
}

// Serialize at 300 C, free the instance, deserialize into a fresh one (straight after
// instantiate, no setup or initialization calls) and continue. `into` may be the other version.
void serialize_restore(const fs::path& from, const fs::path& into) {
  auto fa = Fmu::open(from);
  std::vector<std::uint8_t> bytes;
  std::vector<Outputs> reference;
  {
    auto a = start(*fa, "a");
    double t = 0;
    cool(*a, t, kStep, 150.0);
    void* s = nullptr;
    REQUIRE(a->get_state(&s) == kOK);
    REQUIRE(a->serialize_state(s, bytes) == kOK);
    REQUIRE(a->free_state(&s) == kOK);
    reference = cool(*a, t, kStep);
  }  // freed
  CHECK(bytes.size() > 1000);
  auto fb = Fmu::open(into);
  auto b = fb->instantiate("b");
  void* s = nullptr;
  REQUIRE(b->deserialize_state(bytes, &s) == kOK);
  REQUIRE(b->set_state(s) == kOK);
  REQUIRE(b->free_state(&s) == kOK);
  std::string scenario;
  REQUIRE(b->get_string(vr_of(*fb, "scenario"), scenario) == kOK);  // parameters came with the state
  CHECK(scenario == kSmallScenario);
  double t = 150.0;
  CHECK(cool(*b, t, kStep) == reference);
  REQUIRE(b->terminate() == kOK);

  // Damaged, truncated and foreign bytes: an error with a reason, the instance unharmed.
  auto c = fb->instantiate("c");
  for (int k = 0; k < 4; ++k) {
    std::vector<std::uint8_t> bad = bytes;
    std::string fragment;
    if (k == 0) {
      bad[bad.size() / 2] ^= 0x10;
      fragment = "checksum";
    } else if (k == 1) {
      bad.resize(bad.size() - 100);
      fragment = "FMU state";
    } else if (k == 2) {
      bad.assign(bytes.size(), 0x5a);
      fragment = "not a thermodem FMU state";
    } else {
      bad[16] = 9;  // format version 9
      fragment = "format version 9";
    }
    void* x = nullptr;
    CHECK(c->deserialize_state(bad, &x) == kError);
    CHECK(x == nullptr);
    INFO(c->last_error());
    CHECK(logged(*c, fragment));
  }
  REQUIRE(c->deserialize_state(bytes, &s) == kOK);
  REQUIRE(c->set_state(s) == kOK);
  c->free_state(&s);
}

// The raw state functions of either version, so that a test can pass what the master
// library never would.
struct RawStates {
  const Fmu& fmu;
  void* c;
  bool v2() const { return fmu.version() == 2; }
  int get(void** s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2GetFMUstate(c, s)) : static_cast<int>(fmu.fmi3().fmi3GetFMUState(c, s));
  }
  int set(void* s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SetFMUstate(c, s)) : static_cast<int>(fmu.fmi3().fmi3SetFMUState(c, s));
  }
  int free(void** s) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2FreeFMUstate(c, s))
                : static_cast<int>(fmu.fmi3().fmi3FreeFMUState(c, s));
  }
  int size(void* s, std::size_t* n) const {
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SerializedFMUstateSize(c, s, n))
                : static_cast<int>(fmu.fmi3().fmi3SerializedFMUStateSize(c, s, n));
  }
  int serialize(void* s, std::vector<std::uint8_t>& out) const {
    out.assign(1 << 20, 0);
    return v2() ? static_cast<int>(fmu.fmi2().fmi2SerializeFMUstate(c, s, reinterpret_cast<char*>(out.data()), out.size()))
                : static_cast<int>(fmu.fmi3().fmi3SerializeFMUState(c, s, out.data(), out.size()));
  }
};

bool warned(const Instance& in, const std::string& fragment) {
  for (const auto& r : in.log())
    if (r.status == fmi_master::kWarning && r.message.find(fragment) != std::string::npos) return true;
  return false;
}

// Every state function refuses `bad` with an error and a reason, and leaves the instance
// working; Free is tried with `bad` both as the state and as the address of one.
void refused_everywhere(Instance& in, const RawStates& raw, void* bad, const std::string& fragment) {
  in.clear_log();
  std::size_t n = 0;
  std::vector<std::uint8_t> bytes;
  CHECK(raw.set(bad) == kError);
  CHECK(raw.size(bad, &n) == kError);
  CHECK(raw.serialize(bad, bytes) == kError);
  void* overwrite = bad;  // GetFMUstate into an existing state
  CHECK(raw.get(&overwrite) == kError);
  CHECK(overwrite == bad);
  void* holder = bad;
  CHECK(raw.free(&holder) == kError);  // the address of a variable holding it
  CHECK(holder == bad);
  INFO(in.last_error());
  CHECK(logged(in, fragment));
}

void state_handles(const fs::path& file) {
  auto fmu = Fmu::open(file);
  Settings small;
  small.relax_max = 20;
  auto a = start(*fmu, "a", small);
  auto b = start(*fmu, "b", small);
  const RawStates ra{*fmu, a->handle()}, rb{*fmu, b->handle()};
  double t = 0;
  cool(*a, t, kStep, 30.0);
  const Outputs at30 = read_outputs(*a, 30.0);

  // The standard's way: the address of the variable; the variable is nulled.
  void* s = nullptr;
  REQUIRE(ra.get(&s) == kOK);
  REQUIRE(s != nullptr);
  CHECK(ra.free(&s) == kOK);
  CHECK(s == nullptr);
  void* null_state = nullptr;
  CHECK(ra.free(&null_state) == kOK);  // a null state is ignored

  // fmusim 0.0.39's way: the state itself. Freed, with a warning; from then on a freed state.
  REQUIRE(ra.get(&s) == kOK);
  void* kept = s;
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(s)) == kOK);  // OK: fmusim stops at a warning status
  CHECK(warned(*a, "state itself"));
  refused_everywhere(*a, ra, kept, "freed already");
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(kept)) == kError);  // the freed state itself, again
  CHECK(logged(*a, "freed already"));

  // A state of another instance: refused by `a`, untouched for `b`.
  void* sb = nullptr;
  REQUIRE(rb.get(&sb) == kOK);
  refused_everywhere(*a, ra, sb, "not a live state of instance 'a' but a state of another instance");
  a->clear_log();
  CHECK(ra.free(static_cast<void**>(sb)) == kError);  // itself: another instance's, not read as an address
  CHECK(logged(*a, "a state of another instance than 'a' itself"));
  std::size_t n = 0;
  CHECK(rb.size(sb, &n) == kOK);
  CHECK(n > 1000);
  CHECK(rb.set(sb) == kOK);
  CHECK(rb.free(&sb) == kOK);

  // Foreign pointers: a buffer of the master's, and one whose first word points at it.
  std::uint64_t junk[8] = {0x5a5a5a5a5a5a5a5aull, 1, 2, 3, 4, 5, 6, 7};
  refused_everywhere(*a, ra, junk, "not a live state");
  void* pointer_to_junk[1] = {junk};
  a->clear_log();
  CHECK(ra.free(reinterpret_cast<void**>(junk)) == kError);  // read as an address: 0x5a5a... is no state
  CHECK(ra.free(reinterpret_cast<void**>(pointer_to_junk)) == kError);
  CHECK(logged(*a, "not a live state"));
  CHECK(ra.set(nullptr) == kError);
  CHECK(logged(*a, "null FMU state"));

  // The instance goes on: a new state restores the step it was taken at.
  s = nullptr;  // it held the state freed by value above
  REQUIRE(ra.get(&s) == kOK);
  cool(*a, t, kStep, 60.0);
  REQUIRE(ra.set(s) == kOK);
  CHECK(read_outputs(*a, 30.0) == at30);
  CHECK(ra.free(&s) == kOK);
  // States still live at FreeInstance are freed with the instance.
  REQUIRE(ra.get(&s) == kOK);
  REQUIRE(a->terminate() == kOK);
  REQUIRE(b->terminate() == kOK);
}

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

TEST_CASE("FMI 2 get-state at 300 C then set-state back continues identically", "[fmi]") { get_set_state(kFmu2); }
TEST_CASE("FMI 3 get-state at 300 C then set-state back continues identically", "[fmi]") { get_set_state(kFmu3); }
TEST_CASE("FMI 2 serialized state restores bit-identically into a fresh instance", "[fmi]") {
  serialize_restore(kFmu2, kFmu2);
}
TEST_CASE("FMI 3 serialized state restores bit-identically into a fresh instance", "[fmi]") {
  serialize_restore(kFmu3, kFmu3);
}
TEST_CASE("FMI 3 serialized state restores into an FMI 2 instance of the same build", "[fmi]") {
  serialize_restore(kFmu3, kFmu2);
}

TEST_CASE("FMI 2 FreeFMUstate takes the state or its address, and foreign, other-instance and freed states are refused",
          "[fmi]") {
  state_handles(kFmu2);
}
TEST_CASE("FMI 3 FreeFMUState takes the state or its address, and foreign, other-instance and freed states are refused",
          "[fmi]") {
  state_handles(kFmu3);
}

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
                        "crack_area_density", "softening_bonds"}) {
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

TEST_CASE("thermodem cosim drives the FMU from a CSV and serializes its state between two processes", "[fmi]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-cosim");
  dem::testing::write_text(dir / "cooling.csv", "time [s],T [K]\n0,723.15\n430,293.15\n");
  const std::string common = " --schedule cooling.csv --step 30 --set scenario=" + kSmallScenario +
                             " --set max_dT_per_iteration=0.5 --set relax_max_iterations=200";
  for (const fs::path& file : {kFmu2, kFmu3}) {
    const std::string tag = file.stem().string();
    auto a = dem::testing::run_cli("cosim '" + file.string() + "'" + common + " --out a-" + tag +
                                       " --serialize-at 150 state-" + tag + ".bin --save-state-at 240 --restore-at 300",
                                   dir);
    INFO(a.out << a.err);
    REQUIRE(a.exit_code == 0);
    const std::string csv = dem::testing::slurp(dir / ("a-" + tag) / "outputs.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    CHECK(header ==
          "time [s],T [K],sigma_xx [Pa],sigma_yy [Pa],sigma_zz [Pa],eps_xx [1],eps_yy [1],eps_zz [1],"
          "broken_bonds [1],bonds [1],damage [1],crack_area_density [1/m],T_sample [K],iterations [1],softening_bonds [1],"
          "cracking_kinetic_ratio [1],T_mean [K],T_min [K],T_max [K],T_face_mean [K]");
    std::vector<std::string> rows;
    std::stringstream s(csv);
    std::string line;
    std::getline(s, line);
    while (std::getline(s, line)) rows.push_back(line);
    // 0, 30, ..., 300 (11 rows), restored to 240, then 270 ... 430 (7 rows)
    REQUIRE(rows.size() == 11 + 7);
    CHECK(rows[9] == rows[11]);   // 270 s before and after the restore
    CHECK(rows[10] == rows[12]);  // 300 s
    // A second process continues the serialized state of 150 s.
    auto b = dem::testing::run_cli("cosim '" + file.string() + "'" + common + " --out b-" + tag +
                                       " --restore-from state-" + tag + ".bin",
                                   dir);
    INFO(b.out << b.err);
    REQUIRE(b.exit_code == 0);
    std::stringstream sb(dem::testing::slurp(dir / ("b-" + tag) / "outputs.csv"));
    std::vector<std::string> rows_b;
    std::getline(sb, line);
    while (std::getline(sb, line)) rows_b.push_back(line);
    REQUIRE(rows_b.size() == 1 + 10);  // 150 s, then 180 ... 430
    for (std::size_t k = 0; k < 6; ++k) CHECK(rows_b[k] == rows[5 + k]);  // 150 ... 300 s
  }
  // A schedule column that is not an input is refused.
  dem::testing::write_text(dir / "bad.csv", "time [s],Tx [K]\n0,723.15\n10,713.15\n");
  const auto bad = dem::testing::run_cli("cosim '" + kFmu2.string() + "' --schedule bad.csv --step 5 --out bad", dir);
  CHECK(bad.exit_code != 0);
  CHECK(bad.err.find("'Tx' is not an input") != std::string::npos);
}
