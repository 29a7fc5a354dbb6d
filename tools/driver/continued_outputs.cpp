#include "driver/continued_outputs.hpp"

#include "driver/history_log.hpp"
#include "driver/run_start.hpp"
#include "driver/timeseries.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace thermodem {

namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_header(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

// " (without the column A; with the column B, which this version does not write)": the columns
// of `written` missing from `found`, then those of `found` that `written` lacks.
std::string column_difference(const std::string& found, const std::string& written) {
  const std::vector<std::string> a = split_header(found), b = split_header(written);
  std::string missing, extra;
  for (const std::string& c : b)
    if (std::find(a.begin(), a.end(), c) == a.end()) missing += (missing.empty() ? "" : ", ") + c;
  for (const std::string& c : a)
    if (std::find(b.begin(), b.end(), c) == b.end()) extra += (extra.empty() ? "" : ", ") + c;
  std::string d;
  if (!missing.empty()) d += "without " + missing;
  if (!extra.empty()) d += (d.empty() ? "" : "; ") + ("with " + extra + ", which this version does not write");
  if (d.empty()) d = "the same columns in another order";
  return " (" + d + ")";
}

}  // namespace

std::string foreign_outputs(const fs::path& dir, const dem::Scenario& sc, bool timeseries, bool history) {
  std::vector<std::pair<std::string, std::string>> files;  // name, the header this version writes
  if (timeseries) files.emplace_back("timeseries.csv", TimeSeries::header(has_thermal_stage(sc)));
  if (history) {
    std::string h = HistoryLog::header();
    h.pop_back();  // its newline
    files.emplace_back("history.csv", h);
  }
  for (const auto& [name, header] : files)
    for (const fs::path& f : {dir / (name + ".partial"), dir / name}) {
      std::ifstream in(f, std::ios::binary);
      std::string line;
      if (!in || !std::getline(in, line) || line == header) continue;
      return f.string() + " has the header \"" + line + "\", but this version of thermodem writes \"" + header +
             "\"" + column_difference(line, header) + ": the run was started by another version";
    }
  return {};
}

}  // namespace thermodem
