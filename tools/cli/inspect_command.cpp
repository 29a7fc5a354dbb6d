// `thermodem inspect FILE`: a summary of any file thermodem writes (a checkpoint, a serialized
// state, a sample file, an HDF5 or CSV table, summary.json and the other JSON records), or a
// refusal (exit 2) saying what the file is and what inspect reads.
#include "cli/commands.hpp"
#include "cli/run.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/file_kind.hpp"
#include "thermodem/checkpoints/sample_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace thermodem {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* kReads =
    "inspect reads checkpoints and sample files (HDF5), serialized states, the HDF5 and CSV tables of a run or "
    "sweep (timeseries, history, breaks, results) and its JSON records (summary.json, timings.json, run.json)";

void print_checkpoint(const dem::Checkpoint& c, const std::string& file, const char* label) {
  std::size_t broken = 0;
  for (auto b : c.engine.bonds.broken) broken += b != 0;
  std::printf("%-17s%s\n", label, file.c_str());
  std::printf("scenario:        %s\n", c.scenario_name.c_str());
  std::printf("elements:        %zu\n", c.engine.elements.size());
  std::printf("bonds:           %zu\n", c.engine.bonds.size());
  std::printf("broken:          %zu\n", broken);
  std::printf("temperature:     %.17g K\n", c.engine.temperature_K);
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
  if (c.stage.kind == dem::StageKind::schedule) std::printf(", master time %.17g s", c.stage.master_time_s);
  std::printf("\n");
  std::printf("stepper:         master time %.17g s\n", c.stepper.master_time_s);
  std::printf("history:         %llu records (checksum %016llx; the records are in the run's history.csv)\n",
              static_cast<unsigned long long>(c.stepper.history.records),
              static_cast<unsigned long long>(c.stepper.history.checksum));
  std::printf("outputs:         timeseries.csv %llu bytes, history.csv %llu bytes\n",
              static_cast<unsigned long long>(c.run.timeseries.bytes),
              static_cast<unsigned long long>(c.run.history.bytes));
  std::printf("run:             %s\n", c.meta.run_id.empty() ? "(no id)" : c.meta.run_id.c_str());
  std::printf("format version:  %u\n", static_cast<unsigned>(c.format_version));
  std::printf("code version:    %s\n", c.code_version.c_str());
  std::printf("written:         %s on %s, %.3f s into the run\n", c.meta.created_utc.c_str(), c.meta.host.c_str(),
              c.meta.wall_seconds);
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
    std::printf("run summary:     %s\n", file.string().c_str());
    for (const char* k : {"name", "elements", "bonds", "iterations", "broken_bonds", "damage", "E_M_Pa", "nu_M",
                          "time_step_s"})
      if (j.contains(k)) std::printf("%-17s%s\n", (std::string(k) + ":").c_str(), j[k].dump().c_str());
    for (const auto& [k, v] : j.items())
      if (k.rfind("alpha_M", 0) == 0 && v.is_object() && v.contains("mean"))
        std::printf("%-17s%s 1/K (mean)\n", (k + ":").c_str(), v["mean"].dump().c_str());
    std::printf("stages:          %zu\n", j["stages"].size());
    const json warnings = j.value("warnings", json::array());
    std::printf("warnings:        %zu\n", warnings.size());
    for (const json& w : warnings)
      if (w.is_object() && w.contains("message")) std::printf("  stage %s: %s\n", w["stage"].dump().c_str(),
                                                               w["message"].get<std::string>().c_str());
    return;
  }
  std::printf("JSON record:     %s\n", file.string().c_str());
  for (const auto& [k, v] : j.items())
    std::printf("%-17s%s\n", (k + ":").c_str(),
                v.is_structured() ? (std::to_string(v.size()) + (v.is_array() ? " items" : " keys")).c_str()
                                  : v.dump().c_str());
}

void print_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string header, line;
  std::getline(in, header);
  if (header.rfind("<?xml", 0) == 0 || header.rfind("<VTKFile", 0) == 0)
    throw std::invalid_argument(file.string() + ": a VTK XML file (a ParaView snapshot or its .pvd index): open it in "
                                "ParaView; " + kReads);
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
  auto* cmd = app.add_subcommand("inspect", "summarise a file thermodem wrote (checkpoint, sample, table, record)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("file", *file, "a checkpoint, serialized state, sample file, table or JSON record")->required();
  cmd->callback([&exit_code, file] {
    exit_code = guarded([&] {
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
