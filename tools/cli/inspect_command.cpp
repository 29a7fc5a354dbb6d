// `thermodem inspect FILE`: a summary of any file thermodem writes (a checkpoint, a serialized
// state, an FMU state, a sample file, an HDF5 or CSV table, summary.json and the other JSON
// records, a ParaView snapshot or collection), or a refusal (exit 2) saying what the file is
// and what inspect reads. Numbers are printed as a person reads them: 6 significant digits
// and their unit.
#include "cli/commands.hpp"
#include "driver/run.hpp"
#include "driver/sweep_tables.hpp"
#include "driver/vtk_files.hpp"
#include "fmu/snapshot.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/file_kind.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace thermodem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kReads =
    "inspect reads checkpoints and sample files (HDF5), serialized states and FMU states, the HDF5 and CSV tables "
    "of a run or sweep (timeseries, history, breaks, results), its JSON records (summary.json, timings.json, "
    "run.json) and its ParaView snapshots (.vtu) and collections (.pvd)";

constexpr double kZeroCelsius_K = 273.15;

// `label:` padded to 17 columns (at least one space after it), then `text`.
void line(const std::string& label, const std::string& text) {
  std::printf("%-17s%s\n", (label + ": ").c_str(), text.c_str());
}

// A number to 6 significant digits, with its unit when it has one ("293.15 K").
std::string quantity(double v, const std::string& unit = "") {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return unit.empty() || unit == "1" ? buf : std::string(buf) + " " + unit;
}

std::string temperature_text(double T_K) {
  return quantity(T_K, "K") + " (" + quantity(T_K - kZeroCelsius_K, "°C") + ")";
}

void print_checkpoint(const dem::Checkpoint& c, const std::string& file, const char* label) {
  std::size_t broken = 0;
  for (auto b : c.engine.bonds.broken) broken += b != 0;
  std::printf("%-17s%s\n", label, file.c_str());
  std::printf("scenario:        %s\n", c.scenario_name.c_str());
  std::printf("elements:        %zu\n", c.engine.elements.size());
  std::printf("bonds:           %zu\n", c.engine.bonds.size());
  std::printf("broken:          %zu\n", broken);
  if (!c.engine.bonds.softening.empty()) line("softening", std::to_string(c.engine.bonds.softening.size()) + " bonds in the law");
  {
    const dem::Engine engine(c.engine, 1);  // the facet areas are derived: the crack measures need them
    line("crack surface", "S_c " + quantity(engine.crack_area_density(), "1/m") + " (broken bonds), S_G " +
                              quantity(engine.dissipated_crack_area_density(), "1/m") + " (dissipated energy over G_f)");
  }
  if (!c.engine.break_log.empty()) {
    const dem::BreakEvent& e = c.engine.break_log.front();
    line("first break", "at T = " + temperature_text(e.temperature_K) + ", iteration " + std::to_string(e.iteration));
  }
  line("temperature", temperature_text(c.engine.temperature_K));
  std::printf("iteration:       %llu\n", static_cast<unsigned long long>(c.engine.iteration));
  std::size_t stages = 0;  // of its scenario, when the text parses here
  try {
    stages = scenario_of(c, file).stages.size();
  } catch (const std::exception&) {
  }
  std::printf("stage:           %llu, %s", static_cast<unsigned long long>(c.run.stage_index),
              c.stage.kind != dem::StageKind::none ? dem::stage_kind_name(c.stage.kind)
              : stages > 0 && c.run.stage_index >= stages ? "after the last: the run is over"
                                                          : "not started (the stage starts afresh)");
  if (c.stage.kind != dem::StageKind::none)
    std::printf(" at step %llu (from iteration %llu)", static_cast<unsigned long long>(c.stage.step),
                static_cast<unsigned long long>(c.stage.first_iteration));
  if (c.stage.kind == dem::StageKind::schedule) std::printf(", master time %s", quantity(c.stage.master_time_s, "s").c_str());
  std::printf("\n");
  line("stepper", "master time " + quantity(c.stepper.master_time_s, "s"));
  std::printf("history:         %llu records (checksum %016llx; the records are in the run's history.csv)\n",
              static_cast<unsigned long long>(c.stepper.history.records),
              static_cast<unsigned long long>(c.stepper.history.checksum));
  std::printf("outputs:         timeseries.csv %llu bytes, history.csv %llu bytes\n",
              static_cast<unsigned long long>(c.run.timeseries.bytes),
              static_cast<unsigned long long>(c.run.history.bytes));
  std::printf("run:             %s\n", c.meta.run_id.empty() ? "(no id)" : c.meta.run_id.c_str());
  std::printf("format version:  %u\n", static_cast<unsigned>(c.format_version));
  std::printf("code version:    %s\n", c.code_version.c_str());
  if (c.meta.created_utc.empty())
    line("written", "no record (a state the FMU or the Python module serialized)");
  else
    std::printf("written:         %s on %s, %.3f s into the run\n", c.meta.created_utc.c_str(), c.meta.host.c_str(),
                c.meta.wall_seconds);
}

// A serialized FMU state (cosim --serialize-at, fmusim --final-fmu-state-file): the FMU's
// lifecycle, parameters, inputs and times, then the checkpoint it holds.
void print_fmu_state(const std::string& file, const std::vector<char>& bytes) {
  thermodem::fmu::Snapshot s;
  try {
    s = thermodem::fmu::deserialize_snapshot(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
  } catch (const std::exception& e) {
    throw dem::CheckpointError(file + ": a thermodem FMU state (cosim --serialize-at, fmusim "
                               "--final-fmu-state-file), unreadable: " + e.what());
  }
  line("FMU state", file + " (" + std::to_string(bytes.size()) + " bytes, format " +
                        std::to_string(thermodem::fmu::kStateFormatVersion) + ")");
  line("lifecycle", thermodem::fmu::mode_name(s.mode));
  const auto& p = s.parameters;
  line("parameters", "scenario " + p.scenario + ", seed " + std::to_string(p.seed) + ", threads " +
                         std::to_string(p.threads) + ", boundary " + dem::boundary_name(p.stepper.boundary) +
                         ", relaxation " + dem::relaxation_name(p.stepper.relaxation));
  std::string settings;
  for (const dem::StepperSettingSpec& spec : dem::stepper_setting_specs())
    settings += (settings.empty() ? "" : ", ") + std::string(spec.fmu_name) + " " +
                quantity(dem::value_of(p.stepper, spec), spec.unit);
  line("stepper", settings);
  line("inputs", "T " + temperature_text(s.inputs.T_K) + ", eps " + quantity(s.inputs.eps[0]) + ", " +
                     quantity(s.inputs.eps[1]) + ", " + quantity(s.inputs.eps[2]));
  line("experiment", "start " + quantity(s.start_time_s, "s") +
                         (s.stop_defined ? ", stop " + quantity(s.stop_time_s, "s") : std::string(", no stop time")));
  if (!s.checkpoint) {
    line("sample", "not built yet (the state of an FMU before its initialization)");
    return;
  }
  std::printf("\n");
  print_checkpoint(*s.checkpoint, file, "its checkpoint:");
}

// A ParaView snapshot (.vtu) or collection (.pvd) of a run (cli/snapshots.hpp).
void print_vtk(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.find("type=\"Collection\"") != std::string::npos) {
    const std::vector<PvdEntry> entries = read_pvd(file);
    std::size_t missing = 0;
    for (const PvdEntry& e : entries) missing += !fs::exists(file.parent_path() / e.file);
    line("ParaView collection", file.string());
    line("snapshots", std::to_string(entries.size()) + (missing ? " (" + std::to_string(missing) + " of their files missing)"
                                                                : std::string(", every file present")));
    if (!entries.empty())
      line("time values", quantity(entries.front().time) + " to " + quantity(entries.back().time) +
                              " (a snapshot's T [K], or its iteration in snapshots_by_iteration.pvd)");
    if (!entries.empty()) line("files", entries.front().file + " ... " + entries.back().file);
    return;
  }
  const VtuSummary v = read_vtu(file);
  auto names = [](const std::vector<VtuArray>& arrays) {
    std::string t;
    for (const VtuArray& a : arrays) t += (t.empty() ? "" : ", ") + a.name + (a.components > 1 ? " (3)" : "");
    return t;
  };
  line("ParaView snapshot", file.string() + " (" + std::to_string(v.bytes) + " bytes)");
  line("elements", std::to_string(v.points) + " (points)");
  line("bonds", std::to_string(v.cells) + " (cells), " + std::to_string(v.broken_bonds) + " broken");
  line("temperature", temperature_text(v.T_K));
  line("iteration", std::to_string(v.iteration) + ", DEM time " + quantity(v.time_s, "s"));
  line("point fields", names(v.point_arrays));
  line("cell fields", names(v.cell_arrays));
}

void print_sample(const dem::SampleGeometry& s, const std::string& file) {
  std::size_t inclusion = 0;
  for (dem::Phase p : s.phase) inclusion += p == dem::Phase::inclusion;
  double r_min = s.radius.empty() ? 0 : s.radius.front(), r_max = r_min, r_sum = 0;
  for (double r : s.radius) r_min = std::min(r_min, r), r_max = std::max(r_max, r), r_sum += r;
  const dem::Vec3 side = s.box_max - s.box_min;
  std::printf("sample file:     %s\n", file.c_str());
  std::printf("elements:        %zu (%zu matrix, %zu inclusion)\n", s.radius.size(), s.radius.size() - inclusion,
              inclusion);
  std::printf("bonds:           %zu (coordination %.3f)\n", s.bonds.size(),
              s.radius.empty() ? 0.0 : 2.0 * static_cast<double>(s.bonds.size()) / static_cast<double>(s.radius.size()));
  std::printf("radius:          mean %.6g m, min %.6g m, max %.6g m\n",
              s.radius.empty() ? 0.0 : r_sum / static_cast<double>(s.radius.size()), r_min, r_max);
  std::printf("box:             %.6g x %.6g x %.6g m from (%.6g, %.6g, %.6g) m\n", side.x(), side.y(), side.z(),
              s.box_min.x(), s.box_min.y(), s.box_min.z());
  std::printf("face sets:       x- %zu, x+ %zu, y- %zu, y+ %zu, z- %zu, z+ %zu elements\n", s.faces[0].size(),
              s.faces[1].size(), s.faces[2].size(), s.faces[3].size(), s.faces[4].size(), s.faces[5].size());
}

// A JSON value as a person reads it: a number to 6 digits with the unit its key names, a
// string unquoted, an array or object by its size.
std::string value_text(const std::string& key, const json& v) {
  if (v.is_number_float()) return quantity(v.get<double>(), unit_of_key(key));
  if (v.is_string()) return v.get<std::string>();
  if (v.is_structured()) return std::to_string(v.size()) + (v.is_array() ? " items" : " keys");
  return v.dump();
}

// summary.json: the counts, the first break, the results beside their bounds, the stages.
void print_run_summary(const json& j, const fs::path& file) {
  auto number = [&](const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; };
  auto bounds = [&](const char* lo, const char* hi, double scale, const char* unit, const char* who) {
    if (!j.contains(lo) || !j.contains(hi)) return std::string();
    return std::string(", ") + who + " bounds " + quantity(number(lo) * scale) + " to " +
           quantity(number(hi) * scale, unit);
  };
  line("run summary", file.string());
  for (const char* k : {"name", "elements", "bonds", "iterations"})
    if (j.contains(k)) line(k, value_text(k, j[k]));
  if (j.contains("broken_bonds"))
    line("broken bonds", j["broken_bonds"].dump() + (j.contains("damage") ? " (damage " + quantity(number("damage")) + ")" : ""));
  std::string first = "none";
  for (std::size_t k = 0; k < j["stages"].size(); ++k) {
    const json& st = j["stages"][k];
    if (st.value("broken_bonds", 0) > 0 && st.contains("first_break_T_K") && st["first_break_T_K"].is_number()) {
      first = "at T = " + temperature_text(st["first_break_T_K"].get<double>()) + ", stage " + std::to_string(k + 1) +
              " (" + st.value("type", std::string("?")) + ")";
      break;
    }
  }
  line("first break", first);
  if (j.contains("E_M_Pa"))
    line("E_M", quantity(number("E_M_Pa") * 1e-9, "GPa") + bounds("E_lower_Pa", "E_upper_Pa", 1e-9, "GPa", "Hashin-Shtrikman"));
  if (j.contains("nu_M")) line("nu_M", quantity(number("nu_M")));
  for (const auto& [k, v] : j.items())
    if (k.rfind("alpha_M", 0) == 0 && v.is_object() && v.contains("mean"))
      line(k.substr(0, k.size() - 6), quantity(v["mean"].get<double>(), "1/K") + " (mean)" +
                                          (k == "alpha_M_per_K" ? bounds("alpha_lower_per_K", "alpha_upper_per_K", 1,
                                                                         "1/K", "Levin")
                                                                : ""));
  if (j.contains("time_step_s")) line("time step", quantity(number("time_step_s"), "s"));
  std::string kinds;
  for (const json& st : j["stages"]) kinds += (kinds.empty() ? ": " : ", ") + st.value("type", std::string("?"));
  line("stages", std::to_string(j["stages"].size()) + kinds);
  const json warnings = j.value("warnings", json::array());
  line("warnings", std::to_string(warnings.size()));
  for (const json& w : warnings)
    if (w.is_object() && w.contains("message"))
      std::printf("  stage %s: %s\n", w["stage"].dump().c_str(), w["message"].get<std::string>().c_str());
}

void print_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(file.string() + ": starts like a JSON record but does not parse: " + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument(file.string() + ": JSON but not an object, not a thermodem record");
  if (j.contains("stages") && j.contains("elements") && j.contains("iterations")) {
    print_run_summary(j, file);
    return;
  }
  std::printf("JSON record:     %s\n", file.string().c_str());
  for (const auto& [k, v] : j.items()) line(k, value_text(k, v));
}

void print_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header, line;
  std::getline(in, header);
  if (header.rfind("<?xml", 0) == 0 || header.rfind("<VTKFile", 0) == 0) {
    print_vtk(file);
    return;
  }
  if (header.find(',') == std::string::npos)
    throw std::invalid_argument(file.string() + ": a text file that is not a CSV table of thermodem (its first line has "
                                "no comma-separated header); " + kReads);
  std::size_t rows = 0;
  while (std::getline(in, line)) rows += !line.empty();
  const std::size_t columns = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  std::printf("CSV table:       %s\n", file.string().c_str());
  std::printf("rows:            %zu\n", rows);
  std::printf("columns:         %zu: %s\n", columns, header.c_str());
}

}  // namespace

void add_inspect_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("inspect", "summarise a file thermodem wrote (checkpoint, FMU state, sample, table, record, ParaView file)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("file", *file, "a checkpoint, serialized or FMU state, sample file, table, JSON record or ParaView file")
      ->required();
  cmd->callback([&exit_code, file] {
    exit_code = guarded([&] {
      // An FMU state is the FMU's format (fmi_wrapper/fmu/snapshot.hpp), told by its tag here,
      // above the checkpoints' layer that identify_file() belongs to.
      if (std::ifstream in(*file, std::ios::binary); in) {
        char tag[thermodem::fmu::kFmuStateTagSize] = {};
        in.read(tag, sizeof tag);
        if (thermodem::fmu::has_fmu_state_tag(reinterpret_cast<const std::byte*>(tag), static_cast<std::size_t>(in.gcount()))) {
          in.seekg(0);
          const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
          return print_fmu_state(*file, bytes);
        }
      }
      const dem::FileIdentity id = dem::identify_file(*file);
      const bool hdf5 = id.kind == dem::FileKind::checkpoint || id.kind == dem::FileKind::sample ||
                        id.kind == dem::FileKind::table || id.kind == dem::FileKind::other_hdf5;
      if (id.kind != dem::FileKind::missing && !hdf5 && fs::path(*file).extension() == ".h5")
        throw std::invalid_argument(*file + ": not an HDF5 file (its first bytes are not HDF5's signature), though "
                                    "named .h5; " + kReads);
      // An HDF5 file HDF5 cannot open: the checkpoint reader names why (truncated, damaged).
      if (id.kind == dem::FileKind::other_hdf5 && !id.opened) (void)dem::read_checkpoint(*file);
      switch (id.kind) {
        case dem::FileKind::missing:
          if (std::error_code ec; fs::is_directory(*file, ec))
            throw std::invalid_argument(*file + ": a folder, not a file (a run folder's files: summary.json, "
                                        "timeseries.h5, checkpoints/final.h5, ...)");
          throw std::invalid_argument(*file + ": not found (no such file)");
        case dem::FileKind::checkpoint:
          print_checkpoint(dem::read_checkpoint(*file), *file, "checkpoint:");
          return;
        case dem::FileKind::state_buffer: {
          std::ifstream in(*file, std::ios::binary);
          const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
          dem::Checkpoint c;
          try {
            c = dem::deserialize_checkpoint(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
          } catch (const dem::CheckpointError& e) {
            throw dem::CheckpointError(*file + ": a serialized thermodem state, unreadable: " + e.what());
          }
          print_checkpoint(c, *file, "state buffer:");
          return;
        }
        case dem::FileKind::sample:
          print_sample(dem::read_sample(*file), *file);
          return;
        case dem::FileKind::table: {
          std::printf("HDF5 table:      %s\n", file->c_str());
          std::printf("group:           /%s (%s)\n", id.group.c_str(), id.title.c_str());
          std::printf("rows:            %zu\n", id.rows);
          std::string cols;
          for (const std::string& c : id.columns) cols += (cols.empty() ? "" : ", ") + c;
          std::printf("columns:         %zu: %s\n", id.columns.size(), cols.c_str());
          return;
        }
        case dem::FileKind::other_hdf5:
          throw std::invalid_argument(*file + ": an HDF5 file that thermodem did not write (" +
                                      (id.format.empty() ? std::string("no /format attribute")
                                                         : "/format \"" + id.format + "\"") +
                                      "; expected \"thermodem-checkpoint\", \"thermodem-sample\" or a table group "
                                      "/timeseries, /history or /results); " + kReads);
        case dem::FileKind::json:
          print_json(*file);
          return;
        case dem::FileKind::text:
          print_text(*file);
          return;
        case dem::FileKind::other:
          break;
      }
      throw std::invalid_argument(*file + ": not a file thermodem writes (binary, neither HDF5 nor a serialized "
                                  "state); " + kReads);
    });
  });
}

}  // namespace thermodem
