// Schedules: a schedule stage's body, its points inline or from a CSV file, schedule files
// (`thermodem branch --schedule`), and a scenario's stages replaced by one schedule.
#include "thermodem/scenario/schedule_reader.hpp"

#include "thermodem/core/csv_text.hpp"
#include "thermodem/core/number_text.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>

namespace dem {
namespace scenario_detail {

namespace fs = std::filesystem;

namespace {

// A schedule CSV (csv_text.hpp reads what spreadsheets and editors write): a header
// `time [s],T [K]` (time also in min or h, T also in C), then one point per row.
std::vector<SchedulePoint> read_schedule_csv(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path.string() + ": cannot open the schedule file");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::vector<CsvRow> rows;
  try {
    rows = csv_rows(text);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(path.string() + ": " + e.what());
  }
  if (rows.empty()) throw ScenarioError(path.string() + ": empty schedule file; expected a header `time [s],T [K]` and points");
  double time_scale = 0, T_offset = 0;
  const CsvRow& head = rows.front();
  auto where = [&](const CsvRow& r) { return path.string() + ": line " + std::to_string(r.line) + ": "; };
  if (head.cells.size() != 2)
    throw ScenarioError(where(head) + "the header must name two columns with units, e.g. `time [s],T [K]`, got `" +
                        csv_row_text(head) + "`");
  const std::string& tc = head.cells[0];
  const std::string& Tc = head.cells[1];
  if (tc == "time [s]") time_scale = 1;
  else if (tc == "time [min]") time_scale = 60;
  else if (tc == "time [h]") time_scale = 3600;
  else throw ScenarioError(where(head) + "the first column must be `time [s]` (or [min], [h]), got `" + tc + "`");
  if (Tc == "T [K]") T_offset = 0;
  else if (Tc == "T [C]" || Tc == "T [degC]" || Tc == "T [\u00b0C]") T_offset = 273.15;
  else throw ScenarioError(where(head) + "the second column must be `T [K]` (or `T [C]`), got `" + Tc + "`");
  std::vector<SchedulePoint> points;
  for (std::size_t n = 1; n < rows.size(); ++n) {
    const CsvRow& row = rows[n];
    if (row.cells.size() != 2)
      throw ScenarioError(where(row) + "expected two values (time, T), got " + std::to_string(row.cells.size()) + ": `" +
                          csv_row_text(row) + "`");
    double v[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& c = row.cells[static_cast<std::size_t>(k)];
      std::size_t used = 0;
      try {
        v[k] = std::stod(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (c.empty() || used != c.size() || !std::isfinite(v[k]))
        throw ScenarioError(where(row) + (k == 0 ? "time" : "T") + " must be a finite number, got `" + c + "`");
    }
    SchedulePoint p{v[0] * time_scale, v[1] + T_offset};
    if (!(p.T_K > 0)) throw ScenarioError(where(row) + "T must be > 0 K, got " + shortest_text(p.T_K) + " K");
    if (!points.empty() && !(p.t_s > points.back().t_s))
      throw ScenarioError(where(row) + "times must increase strictly, got " + shortest_text(p.t_s) + " s after " +
                          shortest_text(points.back().t_s) + " s");
    points.push_back(p);
  }
  if (points.size() < 2)
    throw ScenarioError(path.string() + ": a schedule needs at least two points, got " + std::to_string(points.size()));
  return points;
}

}  // namespace

RampControl read_ramp_control(const Context& ctx, const Field& f) {
  const Map m(ctx, f, "rate_control", false);
  RampControl c;
  c.kinetic_ratio = m.number(m.required("kinetic_ratio"));
  if (auto x = m.optional("min_fraction")) c.min_fraction = m.number(*x);
  return c;
}

ScheduleStage read_schedule(const Context& ctx, const Field& body, const fs::path& base_dir) {
  const YAML::Node& node = body.node;
  if (node.IsMap() && node["relax_kinetic_ratio"])
    fail(ctx, node["relax_kinetic_ratio"],
         body.path + ".relax_kinetic_ratio is no longer read: relaxation stops on the outputs' change per "
                     "iteration (relaxation: none|hold|every_step, relax_sigma_tolerance_Pa, relax_eps_tolerance)");
  const Map m(ctx, body, "stages[].schedule", false);
  const auto points = m.optional("points");
  const auto file = m.optional("file");  // a file key: relocate_input_files() knows it too
  if (points.has_value() == file.has_value())
    fail(ctx, body.node, body.path + " must have exactly one of points, file; got " + (points ? "both" : "neither"));
  ScheduleStage s;
  if (points) {
    for (const auto& [t, T] : read_time_points(ctx, *points, 2, any_finite(), greater_than(0), "T_K"))
      s.points.push_back(SchedulePoint{t, T});
  } else {
    const fs::path given = m.string(*file);
    const fs::path path = given.is_absolute() ? given : base_dir / given;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      fail(ctx, file->node, file->path + ": schedule file " + path.string() + " not found");
    s.points = read_schedule_csv(path);
    s.file = path.string();
  }
  if (auto x = m.optional("master_step_s")) s.master_step_s = m.number(*x);
  StepperSettings& st = s.stepper;
  if (auto x = m.optional("max_dT_per_iteration_K")) st.max_dT_per_iteration_K = m.number(*x);
  if (auto x = m.optional("relaxation"))  // the table's choices: the Relaxation values in order
    st.relaxation = static_cast<Relaxation>(m.choice(*x));
  if (auto x = m.optional("relax_sigma_tolerance_Pa")) st.relax_sigma_tolerance_Pa = m.number(*x);
  if (auto x = m.optional("relax_eps_tolerance")) st.relax_eps_tolerance = m.number(*x);
  if (auto x = m.optional("relax_max_iterations")) st.relax_max_iterations = static_cast<std::uint64_t>(m.integer(*x));
  if (auto x = m.optional("rate_control")) st.ramp_control = read_ramp_control(ctx, *x);
  return s;
}

}  // namespace scenario_detail

using namespace scenario_detail;
namespace fs = std::filesystem;

ScheduleStage read_schedule_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw ScenarioError(file.string() + ": schedule file not found");
  ScheduleStage s;
  if (file.extension() == ".csv" || file.extension() == ".CSV") {
    s.points = read_schedule_csv(file);
    s.file = file.string();
    return s;
  }
  const Context ctx{file.string(), {}};
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ": cannot read the schedule: " + e.what());
  }
  const Map top(ctx, Field{root, ""}, "(schedule file)", false);
  return read_schedule(ctx, top.required("schedule"), file.parent_path());
}

std::string scenario_with_schedule(const std::string& yaml_text, const ScheduleStage& schedule,
                                   const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(origin + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(origin + ": the scenario is not a YAML map");
  YAML::Node body(YAML::NodeType::Map);
  YAML::Node points(YAML::NodeType::Sequence);
  for (const SchedulePoint& p : schedule.points) {
    YAML::Node pair(YAML::NodeType::Sequence);
    pair.SetStyle(YAML::EmitterStyle::Flow);
    pair.push_back(shortest_text(p.t_s));
    pair.push_back(shortest_text(p.T_K));
    points.push_back(pair);
  }
  body["points"] = points;
  body["master_step_s"] = shortest_text(schedule.master_step_s);
  const StepperSettings& st = schedule.stepper;
  body["max_dT_per_iteration_K"] = shortest_text(st.max_dT_per_iteration_K);
  body["relaxation"] = relaxation_name(st.relaxation);
  body["relax_sigma_tolerance_Pa"] = shortest_text(st.relax_sigma_tolerance_Pa);
  body["relax_eps_tolerance"] = shortest_text(st.relax_eps_tolerance);
  body["relax_max_iterations"] = std::to_string(st.relax_max_iterations);
  if (st.ramp_control.on()) {
    YAML::Node control(YAML::NodeType::Map);
    control["kinetic_ratio"] = shortest_text(st.ramp_control.kinetic_ratio);
    control["min_fraction"] = shortest_text(st.ramp_control.min_fraction);
    body["rate_control"] = control;
  }
  YAML::Node stage(YAML::NodeType::Map);
  stage["schedule"] = body;
  YAML::Node stages(YAML::NodeType::Sequence);
  stages.push_back(stage);
  root["stages"] = stages;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dem
