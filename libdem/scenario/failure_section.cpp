#include "thermodem/scenario/failure_section.hpp"

#include "thermodem/core/number_text.hpp"
#include "thermodem/scenario/input_files.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dem::scenario_detail {

namespace {

// The nonlocal rule's keys (failure/nonlocal_stress.hpp).
void read_nonlocal_keys(const Context& ctx, const Map& f, Scenario& s) {
  const auto radius = f.optional("nonlocal_radius_m");
  if (s.failure_rule != FailureRule::nonlocal) {
    if (radius) fail(ctx, radius->node, "failure.nonlocal_radius_m is read only with `failure.rule: nonlocal`");
    return;
  }
  if (!radius)
    fail(ctx, f.field().node, "failure.nonlocal_radius_m is required with `failure.rule: nonlocal` (a number > 0, m)");
  s.nonlocal_radius_m = f.number(*radius);
}

// The softening rule needs a fracture energy in every phase that can break.
void check_softening_materials(const Context& ctx, const YAML::Node& section, const Scenario& s) {
  if (s.failure_rule != FailureRule::softening) return;
  const auto check = [&](const Material& m, const char* phase) {
    if (std::isfinite(m.sigma_f_mu_Pa) && !(m.fracture_energy_J_per_m2 > 0))
      fail(ctx, section,
           std::string("failure.rule: softening needs materials.") + phase +
               ".fracture_energy_J_per_m2 (a number > 0, J/m^2): that phase can break (sigma_f_mu_Pa " +
               shortest_text(m.sigma_f_mu_Pa) + ")");
  };
  check(s.matrix, "matrix");
  if (s.inclusion) check(*s.inclusion, "inclusion");
}

}  // namespace

void read_failure_section(const Context& ctx, const Map& root, Scenario& s) {
  const auto x = root.optional("failure");
  if (!x) return;
  const Map f(ctx, *x, "failure", /*null_is_empty=*/true);
  if (auto y = f.optional("rule")) s.failure_rule = static_cast<FailureRule>(f.choice(*y));  // kFailureRuleNames
  read_nonlocal_keys(ctx, f, s);
  check_softening_materials(ctx, x->node, s);
}

}  // namespace dem::scenario_detail

namespace dem {

namespace {

namespace fs = std::filesystem;

// What tells a material file's counterparts under other rules: its material.name, its
// calibration.search_elements and the rule its sigma_f_mu_Pa is calibrated under. None for a
// file that does not read as one with a `calibration:` map.
struct CalibratedFile {
  std::string name;
  std::vector<std::string> search_elements;
  FailureRule rule = FailureRule::paper;
};

std::optional<CalibratedFile> calibrated_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    if (!root.IsMap() || !root["calibration"].IsMap()) return std::nullopt;
    CalibratedFile c;
    if (const YAML::Node m = root["material"]; m.IsMap() && m["name"].IsScalar()) c.name = m["name"].Scalar();
    if (const YAML::Node e = root["calibration"]["search_elements"]; e.IsSequence())
      for (const YAML::Node& n : e) c.search_elements.push_back(n.IsScalar() ? n.Scalar() : std::string());
    c.rule = scenario_detail::calibrated_failure_rule(scenario_detail::Context{file.string(), {}}, root)
                 .value_or(FailureRule::paper);  // the document read once
    return c;
  } catch (const std::exception&) {  // not a material file: no counterpart
    return std::nullopt;
  }
}

// The material files beside `file` (its folder's *.yaml, by name) calibrated under `rule` for
// the same material and search_elements: the file's counterparts under that rule.
std::vector<fs::path> counterparts(const fs::path& file, FailureRule rule) {
  const auto self = calibrated_file(file);
  std::vector<fs::path> found;
  std::error_code ec;
  if (!self) return found;
  for (fs::directory_iterator it(file.parent_path(), ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".yaml" && it->path().filename() != file.filename())
      if (const auto c = calibrated_file(it->path());
          c && c->rule == rule && c->name == self->name && c->search_elements == self->search_elements)
        found.push_back(it->path().lexically_normal());
  std::sort(found.begin(), found.end());
  return found;
}

// The warning of `phase` ("matrix"), whose file `c.file` is calibrated under c.failure_rule,
// run under `rule`. A sweep's copy of a file is named as the file it copies, where that is on
// this machine (input_origin); the counterparts are those beside that file.
GuardWarning rule_warning(const char* phase, const MaterialCalibration& c, FailureRule rule) {
  const fs::path origin = input_origin(c.file);
  std::error_code ec;
  const bool original = !origin.empty() && fs::is_regular_file(origin, ec);
  const fs::path named = original ? origin : c.file;
  const std::string file = named.string(), ran = kFailureRuleNames[static_cast<int>(rule)];
  const std::string key = std::string("materials.") + phase;
  const std::string copy = original ? " (copied to " + c.file.string() + ")"
                           : origin.empty() ? std::string()
                                            : " (a copy of " + origin.string() + ")";
  std::string m = key + ": " + file + copy + " has sigma_f_mu_Pa calibrated under failure rule '" +
                  kFailureRuleNames[static_cast<int>(*c.failure_rule)] + "' (its calibration.failure_rule" +
                  (*c.failure_rule == FailureRule::paper ? "; a record that names none is the paper's" : "") +
                  "), but failure.rule is '" + ran + "': under '" + ran +
                  "' this phase's strength sigma_M_f misses the file's calibrated target. Use a material file "
                  "calibrated under '" + ran + "'";
  const std::vector<fs::path> found = counterparts(named, rule);
  for (std::size_t k = 0; k < found.size(); ++k) m += (k == 0 ? " (" : ", ") + found[k].string();
  if (!found.empty()) m += ")";
  if (rule == FailureRule::nonlocal)
    m += " (thermodem calibrate does not take the nonlocal rule's radius)";
  else
    m += ", write one with `thermodem calibrate --elastic-from " + file + " --failure-rule " + ran + " --out FILE`";
  m += ", set " + key + ".sigma_f_mu_Pa to a value calibrated under '" + ran + "', or run under failure.rule: " +
       kFailureRuleNames[static_cast<int>(*c.failure_rule)];
  return {key + ".calibration.failure_rule", static_cast<double>(*c.failure_rule), static_cast<double>(rule), m};
}

}  // namespace

std::vector<GuardWarning> calibration_warnings(const Scenario& s) {
  std::vector<GuardWarning> out;
  const auto check = [&](const Material& m, const MaterialCalibration& c, const char* phase) {
    if (std::isfinite(m.sigma_f_mu_Pa) && c.failure_rule && *c.failure_rule != s.failure_rule)
      out.push_back(rule_warning(phase, c, s.failure_rule));
  };
  check(s.matrix, s.calibration[0], "matrix");
  if (s.inclusion) check(*s.inclusion, s.calibration[1], "inclusion");
  return out;
}

}  // namespace dem
