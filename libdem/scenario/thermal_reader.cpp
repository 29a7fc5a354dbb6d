#include "thermodem/scenario/thermal_reader.hpp"

#include "thermodem/core/types.hpp"
#include "thermodem/thermal/conduction.hpp"
#include "thermodem/virtual_tests/thermal_stage.hpp"

#include <iterator>
#include <stdexcept>

namespace dem::scenario_detail {
namespace {

// A face value: a number, or a list of [t_s, value] points (t increasing strictly).
TimeFunction read_function(const Context& ctx, const Map& m, const Field& f, const Range& range) {
  TimeFunction fn;
  if (!f.node.IsSequence()) {
    fn.points.emplace_back(0.0, m.number(f));
    return fn;
  }
  fn.points = read_time_points(ctx, f, 1, at_least(0), range, "value");
  return fn;
}

// One face's condition and the values it needs (and no others).
ThermalFaceSpec read_face(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "stages[].thermal.faces.<face>", false);
  ThermalFaceSpec s;
  const Field condition = m.required("condition");
  s.kind = static_cast<std::uint8_t>(m.choice(condition));  // kFaceConditionNames, in order
  const auto kind = static_cast<FaceCondition>(s.kind);
  const char* value = kind == FaceCondition::temperature ? "T_K"
                      : kind == FaceCondition::flux      ? "q_W_per_m2"
                      : kind == FaceCondition::convection ? "T_inf_K"
                                                          : nullptr;
  for (const char* key : {"T_K", "q_W_per_m2", "T_inf_K", "h_W_per_m2_K"}) {
    const bool needed = (value && std::string(key) == value) ||
                        (kind == FaceCondition::convection && std::string(key) == "h_W_per_m2_K");
    const auto x = m.optional(key);
    if (needed && !x)
      fail(ctx, f.node, m.child_path(key) + " is required with condition " + kFaceConditionNames[s.kind]);
    if (!needed && x)
      fail(ctx, x->node, x->path + " does not apply to condition " + std::string(kFaceConditionNames[s.kind]));
  }
  if (value) {
    const Range range = kind == FaceCondition::flux ? any_finite() : greater_than(0);
    s.value = read_function(ctx, m, m.required(value), range);
  }
  if (kind == FaceCondition::convection) s.h = read_function(ctx, m, m.required("h_W_per_m2_K"), at_least(0));
  return s;
}

}  // namespace

ThermalStage read_thermal_stage(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "stages[].thermal", false);
  ThermalStage s;
  s.duration_s = m.number(m.required("duration_s"));
  if (auto x = m.optional("time_step_s")) s.time_step_s = m.number(*x);
  if (auto x = m.optional("scheme")) s.scheme = static_cast<std::uint8_t>(m.choice(*x));  // kThermalSchemeNames
  if (auto x = m.optional("initial_T_K")) s.initial_T_K = m.number(*x);
  if (auto x = m.optional("broken_conductance_fraction")) s.broken_conductance_fraction = m.number(*x);
  if (auto x = m.optional("mechanics")) s.mechanics = static_cast<StageSolver>(m.choice(*x));  // kStageSolverNames
  if (auto x = m.optional("iterations_per_step")) s.iterations_per_step = static_cast<std::size_t>(m.integer(*x));
  if (auto x = m.optional("frozen")) s.frozen = m.flag(*x);
  if (auto x = m.optional("held_faces")) {
    if (!x->node.IsSequence()) fail(ctx, x->node, x->path + " must be a list of face names, got " + describe(x->node));
    const std::vector<std::string> names(std::begin(kFaceNames), std::end(kFaceNames));
    for (std::size_t k = 0; k < x->node.size(); ++k)
      s.held_faces.push_back(static_cast<int>(
          read_choice(ctx, Field{x->node[k], x->path + "[" + std::to_string(k) + "]"}, names)));
  }
  if (auto x = m.optional("faces")) {
    const Map faces(ctx, *x, "stages[].thermal.faces", /*null_is_empty=*/true);
    if (auto all = faces.optional("all"))
      for (ThermalFaceSpec& face : s.faces) face = read_face(ctx, *all);
    for (int k = 0; k < kFaceCount; ++k)
      if (auto one = faces.optional(kFaceNames[k])) s.faces[k] = read_face(ctx, *one);
  }
  if (s.scheme == static_cast<std::uint8_t>(ThermalScheme::implicit_euler) && !m.has("time_step_s"))
    fail(ctx, f.node, m.child_path("time_step_s") + " is required with scheme implicit (the default)");
  try {
    check_thermal_stage(s);
  } catch (const std::invalid_argument& e) {
    fail(ctx, f.node, f.path + "." + e.what());
  }
  return s;
}

}  // namespace dem::scenario_detail
