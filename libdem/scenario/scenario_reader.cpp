// Scenario YAML -> validated spec structs (scenario.hpp). Every key is checked (unknown
// keys, types, ranges, required keys) and every message names the origin, the dotted key
// path, the value found and what was expected. Each map's keys, and each value's type, range
// and choices, come from the key table (scenario_keys.cpp), which docs/scenarios.md lists.
#include "thermodem/scenario/notch_reader.hpp"
#include "thermodem/scenario/stepper_reader.hpp"
#include "thermodem/scenario/thermal_reader.hpp"
#include "thermodem/scenario/failure_section.hpp"
#include "thermodem/scenario/overrides.hpp"
#include "thermodem/scenario/schedule_reader.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/yaml_fields.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

namespace dem {

std::optional<FailureRule> scenario_detail::calibrated_failure_rule(const Context& ctx, const YAML::Node& root) {
  const Map top(ctx, Field{root, ""}, "(material file)", false);
  const auto record = top.optional("calibration");
  if (!record || !record->node.IsMap()) return std::nullopt;
  const YAML::Node rule = record->node["failure_rule"];
  if (!rule) return FailureRule::paper;
  const ScenarioKey& key = scenario_key("(material file).calibration", "failure_rule");
  return static_cast<FailureRule>(read_choice(ctx, Field{rule, "calibration.failure_rule"}, key.choices));
}

namespace {

using namespace scenario_detail;
namespace fs = std::filesystem;

Material read_material(const Context& ctx, const Field& f, const std::string& default_name,
                       const fs::path& base_dir, MaterialCalibration* calibration = nullptr);

// The `material:` map of a material file's document. Of its `calibration:` record only the
// failure rule is validated; the file, the rule and `targets.nu_M` (when a finite number) go
// to *calibration.
Material read_material_document(const fs::path& path, const YAML::Node& root, const std::string& default_name,
                                MaterialCalibration* calibration = nullptr) {
  const Context inner{path.string(), {}};
  const Map top(inner, Field{root, ""}, "(material file)", false);
  if (calibration) {
    *calibration = MaterialCalibration{path.lexically_normal(), std::nullopt, calibrated_failure_rule(inner, root)};
    try {
      const YAML::Node nu = root["calibration"]["targets"]["nu_M"];
      if (nu && nu.IsScalar() && std::isfinite(nu.as<double>())) calibration->nu_M = nu.as<double>();
    } catch (const YAML::Exception&) {  // a record of another shape: no reference
    }
  }
  return read_material(inner, top.required("material"), default_name, path.parent_path());
}

// A material: its keys, or `file:` naming a calibrated material file (its `material:` map,
// see scenarios/materials/) whose values the other keys given here override. The file's
// calibration goes to *calibration, its nu_M while no key that sets nu_M (E_mu_Pa, R_mu, nu_mu)
// overrides the file's, its failure rule while sigma_f_mu_Pa does not.
Material read_material(const Context& ctx, const Field& f, const std::string& default_name,
                       const fs::path& base_dir, MaterialCalibration* calibration) {
  const Map m(ctx, f, "materials.<phase>", /*null_is_empty=*/false);
  Material mat;
  mat.name = default_name;
  const auto file = m.optional("file");  // a file key: relocate_input_files() knows it too
  if (file) {
    const fs::path path = base_dir / m.string(*file);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      fail(ctx, file->node, file->path + ": material file " + path.string() + " not found");
    YAML::Node root;
    try {
      root = YAML::LoadFile(path.string());
    } catch (const YAML::Exception& e) {
      fail(ctx, file->node, file->path + ": cannot read " + path.string() + ": " + e.what());
    }
    mat = read_material_document(path, root, default_name, calibration);
    if (calibration && (m.optional("E_mu_Pa") || m.optional("R_mu") || m.optional("nu_mu"))) calibration->nu_M.reset();
    if (calibration && m.optional("sigma_f_mu_Pa")) calibration->failure_rule.reset();
  }
  // Required unless a file gave them.
  auto number = [&](const char* key, double& out) {
    if (auto x = file ? m.optional(key) : std::optional<Field>(m.required(key))) out = m.number(*x);
  };
  if (auto x = m.optional("name")) mat.name = m.string(*x);
  number("E_mu_Pa", mat.E_mu_Pa);
  number("R_mu", mat.R_mu);
  if (auto x = m.optional("nu_mu")) mat.nu_mu = m.number(*x);
  number("alpha_mu_per_K", mat.alpha_mu_per_K);
  number("density_kg_per_m3", mat.density_kg_per_m3);
  if (auto x = m.optional("sigma_f_mu_Pa")) mat.sigma_f_mu_Pa = m.number_or_inf(*x);
  if (auto x = m.optional("conductivity_W_per_m_K")) mat.conductivity_W_per_m_K = m.number(*x);
  if (auto x = m.optional("specific_heat_J_per_kg_K")) mat.specific_heat_J_per_kg_K = m.number(*x);
  if (auto x = m.optional("fracture_energy_J_per_m2")) mat.fracture_energy_J_per_m2 = m.number(*x);
  return mat;
}

PackingSpec read_build(const Context& ctx, const Field& f, std::uint64_t default_seed) {
  const Map m(ctx, f, "sample.build", /*null_is_empty=*/false);
  PackingSpec p;
  p.elements = static_cast<std::size_t>(m.integer(m.required("elements")));
  p.box_side_m = m.number(m.required("box_side_m"));
  if (auto x = m.optional("radius_range")) p.radius_range = m.number(*x);  // paper section 4.3
  if (auto x = m.optional("solid_fraction")) p.solid_fraction = m.number(*x);
  p.seed = default_seed;
  if (auto x = m.optional("seed")) p.seed = m.unsigned_integer(*x);
  if (auto x = m.optional("face_tolerance")) p.face_tolerance = m.number(*x);
  if (auto x = m.optional("boundary"))  // the table's choices: walls, periodic
    p.boundary = m.choice(*x) == 1 ? PackingBoundary::periodic : PackingBoundary::walls;
  return p;
}

// Random spherical inclusions (paper section 6). volume_fraction is required unless
// centred_single (one inclusion at the box centre) is true.
InclusionSpec read_inclusions(const Context& ctx, const Field& f, std::uint64_t default_seed) {
  const Map m(ctx, f, "sample.inclusions", /*null_is_empty=*/false);
  InclusionSpec spec;
  if (auto x = m.optional("centred_single")) spec.centred_single = m.flag(*x);
  const auto fraction = spec.centred_single ? m.optional("volume_fraction")
                                            : std::optional<Field>(m.required("volume_fraction"));
  if (fraction) spec.volume_fraction = m.number(*fraction);
  if (auto x = m.optional("mean_radius_m")) spec.mean_radius_m = m.number(*x);
  if (auto x = m.optional("radius_spread")) spec.radius_spread = m.number(*x);
  spec.seed = default_seed;
  if (auto x = m.optional("seed")) spec.seed = m.unsigned_integer(*x);
  return spec;
}

SampleSpec read_sample(const Context& ctx, const Field& f, std::uint64_t default_seed,
                       const fs::path& base_dir) {
  const Map m(ctx, f, "sample", /*null_is_empty=*/false);
  const auto build = m.optional("build");
  const auto load = m.optional("load");  // a file key: relocate_input_files() knows it too
  if (build.has_value() == load.has_value())
    fail(ctx, f.node,
         f.path + " must have exactly one of build, load; got " + (build ? "both" : "neither"));
  SampleSpec s;
  if (build) s.build = read_build(ctx, *build, default_seed);
  if (load) {
    const fs::path given = m.string(*load);
    const fs::path resolved = given.is_absolute() ? given : base_dir / given;
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      fail(ctx, load->node,
           load->path + " must name an existing sample file, got " + describe(load->node) +
               " (" + (fs::exists(resolved, ec) ? "not a regular file: " : "not found: ") +
               resolved.string() + ")");
    s.load = resolved;
  }
  if (auto x = m.optional("inclusions")) s.inclusions = read_inclusions(ctx, *x, default_seed);
  if (auto x = m.optional("notch"))
    s.notch = read_notch(ctx, *x, s.build ? std::optional<double>(s.build->box_side_m) : std::nullopt);
  return s;
}

IntegratorSpec read_integrator(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "integrator", /*null_is_empty=*/true);
  IntegratorSpec spec;
  if (auto x = m.optional("scheme"))  // the table's choices: velocity_verlet, tchamwa_wielgosz
    spec.scheme = m.choice(*x) == 0 ? Scheme::velocity_verlet : Scheme::tchamwa_wielgosz;
  if (auto x = m.optional("phi")) spec.phi = m.number(*x);
  if (auto x = m.optional("safety_factor_k")) spec.safety_factor_k = m.number(*x);  // >= 2 pi, eq. (10)
  if (auto x = m.optional("time_step_s")) spec.time_step_s = m.number(*x);
  if (auto x = m.optional("local_damping")) spec.local_damping = m.number(*x);
  return spec;
}

std::size_t read_count(const Map& m, const Field& f) { return static_cast<std::size_t>(m.integer(f)); }

// Macroscopic properties of one phase (paper Table 1), for the analytic references.
IsotropicPhase read_phase(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "reference.<phase>", false);
  IsotropicPhase p;
  p.E_Pa = m.number(m.required("E_Pa"));
  p.nu = m.number(m.required("nu"));
  p.alpha_per_K = m.number(m.required("alpha_per_K"));
  return p;
}

// The CTE regressions of a dilatometry stage: a list of {key, from_K, to_K}.
std::vector<AlphaFit> read_fits(const Context& ctx, const Field& f) {
  if (!f.node.IsSequence()) fail(ctx, f.node, f.path + " must be a list of {key, from_K, to_K}, got " + describe(f.node));
  std::vector<AlphaFit> fits;
  for (std::size_t k = 0; k < f.node.size(); ++k) {
    const Field item{f.node[k], f.path + "[" + std::to_string(k) + "]"};
    const Map m(ctx, item, "stages[].dilatometry.fits[]", false);
    AlphaFit fit;
    const Field key = m.required("key");
    fit.key = m.string(key);
    if (fit.key.size() < 7 || fit.key.compare(fit.key.size() - 6, 6, "_per_K") != 0)
      fail(ctx, key.node, key.path + " must end in _per_K (it names a summary value in 1/K), got " + describe(key.node));
    fit.from_K = m.number(m.required("from_K"));
    const Field to = m.required("to_K");
    fit.to_K = m.number(to);
    if (fit.to_K == fit.from_K) fail(ctx, to.node, to.path + " must differ from from_K");
    fits.push_back(fit);
  }
  return fits;
}

// Reads the stage list; `temperature_K` follows the dilatometry ramps, which must keep it > 0.
std::vector<Stage> read_stages(const Context& ctx, const Field& f, double temperature_K,
                               const fs::path& base_dir) {
  if (!f.node.IsSequence())
    fail(ctx, f.node, f.path + " must be a list of stages, got " + describe(f.node));
  if (f.node.size() == 0)
    fail(ctx, f.node, f.path + " must list at least one stage (dilatometry, tensile, relax, schedule, thermal)");
  std::vector<Stage> stages;
  for (std::size_t k = 0; k < f.node.size(); ++k) {
    const Field item{f.node[k], f.path + "[" + std::to_string(k) + "]"};
    if (!item.node.IsMap() || item.node.size() != 1)
      fail(ctx, item.node,
           item.path + " must be a map with one key (dilatometry, tensile, relax, schedule or thermal), got " +
               (item.node.IsMap() ? "a map with " + std::to_string(item.node.size()) + " keys"
                                  : describe(item.node)));
    const Map outer(ctx, item, "stages[]", /*null_is_empty=*/true);
    const auto& [kind, body] = outer.entries().front();
    if (kind == "dilatometry") {
      const Map m(ctx, body, "stages[].dilatometry", false);
      DilatometryStage s;
      const Field delta = m.required("delta_T_K");
      s.delta_T_K = m.number(delta);
      if (s.delta_T_K == 0)
        fail(ctx, delta.node,
             delta.path + " must be a non-zero number (negative for cooling), got " +
                 describe(delta.node));
      s.dT_per_iteration_K = m.number(m.required("dT_per_iteration_K"));
      if (auto x = m.optional("relax_iterations")) s.relax_iterations = read_count(m, *x);
      if (auto x = m.optional("fits")) s.fits = read_fits(ctx, *x);
      if (auto x = m.optional("solver")) s.solver = static_cast<StageSolver>(m.choice(*x));  // kStageSolverNames
      if (auto x = m.optional("rate_control")) {
        s.control = read_ramp_control(ctx, *x);
        if (s.solver != StageSolver::explicit_dynamics && s.control.on())
          fail(ctx, x->node, x->path + " takes an explicit ramp; this stage's solver is " +
                                 kStageSolverNames[static_cast<int>(s.solver)] + " (solver: explicit, or no rate_control)");
      }
      temperature_K += s.delta_T_K;
      if (!(temperature_K > 0))
        fail(ctx, delta.node,
             delta.path + " = " + describe(delta.node) + " takes the temperature to " +
                 shortest_text(temperature_K) + " K; it must stay > 0 K");
      stages.emplace_back(s);
    } else if (kind == "tensile") {
      const Map m(ctx, body, "stages[].tensile", false);
      TensileStage s;
      s.displacement_per_iteration_m = m.number(m.required("displacement_per_iteration_m"));
      s.max_strain = m.number(m.required("max_strain"));
      if (auto x = m.optional("hold_iterations")) s.hold_iterations = read_count(m, *x);
      if (auto x = m.optional("frozen")) s.frozen = m.flag(*x);
      if (auto x = m.optional("failure_drop")) s.failure_drop = m.number(*x);
      if (auto x = m.optional("stop_at_failure")) s.stop_at_failure = m.flag(*x);
      if (auto x = m.optional("solver")) s.solver = static_cast<StageSolver>(m.choice(*x));  // kStageSolverNames
      stages.emplace_back(s);
    } else if (kind == "thermal") {
      stages.emplace_back(read_thermal_stage(ctx, body));
    } else if (kind == "schedule") {
      ScheduleStage s = read_schedule(ctx, body, base_dir);
      temperature_K = s.points.back().T_K;
      stages.emplace_back(std::move(s));
    } else {
      const Map m(ctx, body, "stages[].relax", false);
      RelaxStage s;
      s.iterations = read_count(m, m.required("iterations"));
      stages.emplace_back(s);
    }
  }
  return stages;
}

Scenario read_root(const Context& ctx, const YAML::Node& root, const fs::path& base_dir) {
  const Map m(ctx, Field{root, ""}, "", /*null_is_empty=*/false);
  Scenario s;
  s.name = m.string(m.required("name"));
  if (auto x = m.optional("seed")) s.seed = m.unsigned_integer(*x);
  if (auto x = m.optional("threads")) s.threads = static_cast<int>(m.integer(*x));  // in [0, kMaxThreads] (the key table)
  s.sample = read_sample(ctx, m.required("sample"), s.seed, base_dir);

  const Map materials(ctx, m.required("materials"), "materials", false);
  if (auto x = materials.optional("interface_bonds"))  // the table's choices: kInterfaceBondsNames
    s.interface_bonds = static_cast<InterfaceBonds>(materials.choice(*x));
  s.matrix = read_material(ctx, materials.required("matrix"), "matrix", base_dir, &s.calibration[0]);
  if (auto x = materials.optional("inclusion"))
    s.inclusion = read_material(ctx, *x, "inclusion", base_dir, &s.calibration[1]);
  if (const auto& inc = s.sample.inclusions;
      inc && (inc->centred_single || inc->volume_fraction > 0) && !s.inclusion)
    fail(ctx, materials.field().node,
         "materials.inclusion is required when sample.inclusions places inclusions (" +
             (inc->centred_single ? std::string("centred_single: true")
                                  : "volume_fraction " + shortest_text(inc->volume_fraction)) +
             ")");

  read_failure_section(ctx, m, s);
  if (auto x = m.optional("integrator")) s.integrator = read_integrator(ctx, *x);
  if (auto x = m.optional("temperature")) {
    const Map t(ctx, *x, "temperature", /*null_is_empty=*/true);
    if (auto y = t.optional("initial_K")) s.initial_temperature_K = t.number(*y);
  }
  s.stages = read_stages(ctx, m.required("stages"), s.initial_temperature_K, base_dir);
  if (auto x = m.optional("reference")) {
    const Map r(ctx, *x, "reference", false);
    s.reference = ReferencePhases{read_phase(ctx, r.required("matrix")), read_phase(ctx, r.required("inclusion"))};
  }
  if (auto x = m.optional("output")) {
    const Map o(ctx, *x, "output", /*null_is_empty=*/true);
    if (auto y = o.optional("every_iterations")) s.output.every_iterations = read_count(o, *y);
    if (auto y = o.optional("snapshots_every_iterations")) s.output.snapshots_every_iterations = read_count(o, *y);
  }
  if (auto x = m.optional("stepper")) s.stepper_thermal = read_stepper_section(ctx, *x);
  if (auto x = m.optional("guards")) {  // thresholds > 0, or inf: that guard off
    const Map g(ctx, *x, "guards", /*null_is_empty=*/true);
    if (auto y = g.optional("escape_fraction")) s.guards.escape_fraction = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("kinetic_energy_factor")) s.guards.kinetic_energy_factor = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("residual_force_ratio")) s.guards.residual_force_ratio = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("kinetic_strain_ratio")) s.guards.kinetic_strain_ratio = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("cracking_kinetic_ratio")) s.guards.cracking_kinetic_ratio = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("modulus_fit_mismatch")) s.guards.modulus_fit_mismatch = read_positive_or_inf(ctx, *y);
    if (auto y = g.optional("nu_calibration_offset")) s.guards.nu_calibration_offset = read_positive_or_inf(ctx, *y);
  }
  return s;
}

// How many YAML documents the text holds. Not YAML::LoadAll: yaml-cpp 0.7 (Debian 12's) loops
// forever, a null document more per turn until memory runs out, on a token that starts no node
// where a document should start (a stray ',': found by tests/fuzz/fuzz_scenario; yaml-cpp issue
// 1040, fixed upstream after 0.8 by its pull request 1319). A document that starts where the
// one before it started is that token: a syntax error at its place.
std::size_t count_documents(const std::string& yaml_text) {
  struct Starts final : YAML::EventHandler {
    YAML::Mark start;
    void OnDocumentStart(const YAML::Mark& mark) override { start = mark; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  };
  std::istringstream in(yaml_text);
  YAML::Parser parser(in);
  Starts starts;
  std::size_t n = 0;
  int previous = -1;
  while (parser.HandleNextDocument(starts)) {
    if (n > 0 && starts.start.pos == previous) {
      const char c = static_cast<std::size_t>(previous) < yaml_text.size() ? yaml_text[previous] : ' ';
      throw YAML::ParserException(starts.start, std::string("unexpected '") + c + "' where a value should start");
    }
    previous = starts.start.pos;
    ++n;
  }
  return n;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin,
                        const fs::path& base_dir, const std::vector<std::string>& overrides) {
  const Context ctx{origin, overrides};
  std::size_t documents = 0;
  YAML::Node root;
  try {
    documents = count_documents(yaml_text);
    if (documents == 1) root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null())
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " +
              std::to_string(e.mark.column + 1);
    throw ScenarioError(origin + ": YAML syntax error" + where + ": " + e.msg);
  }
  if (documents == 0) throw ScenarioError(origin + ": the scenario is empty; expected a YAML map");
  if (documents > 1)
    throw ScenarioError(origin + ": contains " + std::to_string(documents) + " YAML documents; expected one");
  Scenario s;
  try {
    s = read_root(ctx, root, base_dir);
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {  // not expected: the reader never converts blindly
    throw ScenarioError(origin + ": " + e.what());
  }
  s.text = yaml_text;
  return s;
}

namespace {

YAML::Node load_material_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ScenarioError(file.string() + ": material file not found");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ": cannot read the material file: " + e.what());
  }
}

}  // namespace

Material read_material_file(const fs::path& file) {
  return read_material_document(file, load_material_file(file), file.stem().string());
}

FailureRule read_calibrated_failure_rule(const fs::path& file) {
  return calibrated_failure_rule(Context{file.string(), {}}, load_material_file(file)).value_or(FailureRule::paper);
}

Scenario read_scenario(const fs::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw ScenarioError(file.string() + ": scenario file not found");
  if (fs::is_directory(file, ec))
    throw ScenarioError(file.string() + ": is a directory, expected a scenario file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": cannot open the scenario file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ScenarioError(file.string() + ": error reading the scenario file");
  Scenario s = parse_scenario(apply_overrides(text, overrides, file.string()), file.string(),
                              file.parent_path(), overrides);
  s.file = file;
  return s;
}

}  // namespace dem
