#include "driver/sweep_tables.hpp"

#include "driver/atomic_file.hpp"
#include "thermodem/checkpoints/table_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <sstream>

namespace thermodem {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();


// A CSV field: quoted when it holds a comma, a quote, a line break or edge spaces.
std::string csv_field(const std::string& s) {
  const bool quote = s.find_first_of(",\"\n\r") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Shortest decimal text that reads back as v.
std::string number_text(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

// A scalar cell: its text in the CSV and, when it is a number, its value.
struct Cell {
  std::string text;
  double number = kNone;
  bool numeric = false;
  bool present = false;
};

Cell json_cell(const ordered_json& v) {
  Cell c;
  if (v.is_null()) return c;
  c.present = true;
  if (v.is_string()) {
    c.text = v.get<std::string>();
  } else if (v.is_boolean()) {
    c.text = v.get<bool>() ? "true" : "false";
  } else {
    c.text = v.dump();  // integers as integers, doubles as their shortest round-trip text
    c.number = v.get<double>();
    c.numeric = true;
  }
  return c;
}

// A varied value as written (YAML text); numeric when the whole text is a finite number.
Cell yaml_cell(const std::string& text) {
  Cell c;
  if (text.empty()) return c;  // ~: the base scenario's value
  c.text = text;
  c.present = true;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (!text.empty() && end == begin + text.size() && std::isfinite(v)) {
    c.number = v;
    c.numeric = true;
  }
  return c;
}

// Every scalar of a summary, keyed by its dotted path, in the summary's order. The guards'
// warnings (a list in the order they fired) become one column per stage and quantity,
// `warnings.stages.<k>.<quantity>`, holding the value that was doubted, so a column means the
// same in every run; their messages stay in each run's summary.json.
void flatten(const ordered_json& j, const std::string& path, std::vector<std::pair<std::string, Cell>>& out) {
  if (path == "warnings" && j.is_array()) {
    for (const ordered_json& w : j)
      if (w.is_object() && w.contains("stage") && w.contains("quantity") && w.contains("value"))
        out.push_back({"warnings.stages." + w["stage"].dump() + "." + w["quantity"].get<std::string>(),
                       json_cell(w["value"])});
    return;
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(*it, path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) flatten(j[k], path + "." + std::to_string(k), out);
  } else {
    out.push_back({path, json_cell(j)});
  }
}

// The table of a sweep: columns, each a key, a unit and one cell per run.
struct Column {
  std::string key;
  std::string unit;  // "" for text
  std::vector<Cell> cells;
  bool numeric() const {
    bool any = false;
    for (const Cell& c : cells) {
      if (c.present && !c.numeric) return false;
      any = any || c.present;
    }
    return any;
  }
  std::string header() const { return unit.empty() ? key : key + " [" + unit + "]"; }
};

std::string unit_for(const std::string& key, bool numeric) {
  if (!numeric) return "";
  const std::string u = unit_of_key(key);
  return u.empty() ? "1" : u;
}

// The summary columns in one order for all runs: each key after the key it follows in the
// first run that has it, so that runs with more or fewer keys merge into the summary's order.
std::vector<std::string> merged_keys(const std::vector<std::vector<std::pair<std::string, Cell>>>& rows) {
  std::vector<std::string> order;
  std::map<std::string, std::size_t> seen;
  for (const auto& row : rows) {
    std::size_t after = 0;  // insert position: just after the previous key of this row
    for (const auto& [key, cell] : row) {
      if (auto it = seen.find(key); it != seen.end()) {
        after = it->second + 1;
        continue;
      }
      order.insert(order.begin() + static_cast<long>(after), key);
      seen.clear();
      for (std::size_t k = 0; k < order.size(); ++k) seen[order[k]] = k;
      after = seen[key] + 1;
    }
  }
  return order;
}

void write_csv(const fs::path& file, const std::vector<Column>& columns, std::size_t rows) {
  std::ostringstream o;
  for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << csv_field(columns[c].header());
  o << '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << csv_field(columns[c].cells[r].text);
    o << '\n';
  }
  write_file_atomically(file, o.str());
}

Cell text_cell(const std::string& s) { return Cell{s, kNone, false, !s.empty()}; }
Cell number_cell(double v) { return std::isnan(v) ? Cell{} : Cell{number_text(v), v, true, true}; }
Cell count_cell(std::size_t n) { return Cell{std::to_string(n), static_cast<double>(n), true, true}; }

void write_results_h5(const fs::path& file, const std::vector<Column>& columns) {
  std::vector<dem::TableColumn> numeric;
  std::vector<dem::TextColumn> text;
  for (const Column& c : columns) {
    if (c.numeric()) {
      dem::TableColumn t{c.key, c.unit, {}};
      for (const Cell& cell : c.cells) t.values.push_back(cell.present ? cell.number : kNone);
      numeric.push_back(std::move(t));
    } else {
      dem::TextColumn t{c.key, {}};
      for (const Cell& cell : c.cells) t.values.push_back(cell.text);
      text.push_back(std::move(t));
    }
  }
  dem::write_table_hdf5(file, "thermodem sweep results (the rows of results.csv)", numeric, text, "results");
}

}  // namespace

MeanSd mean_and_sd(const std::vector<double>& x) {
  MeanSd r{kNone, kNone};
  if (x.empty()) return r;
  double offset = 0;
  for (double v : x) offset += v - x.front();
  r.mean = x.front() + offset / static_cast<double>(x.size());
  if (x.size() < 2) return r;
  double ss = 0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  return r;
}

std::string unit_of_key(const std::string& dotted_key) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_kg_per_m3", "kg/m3"}, {"_m_per_s", "m/s"}, {"_per_K", "1/K"}, {"_per_m", "1/m"}, {"_Pa", "Pa"},
      {"_K", "K"},             {"_m", "m"},             {"_s", "s"},         {"_J", "J"},       {"_N", "N"}};
  std::vector<std::string> parts;
  std::string part;
  for (char c : dotted_key + ".") {
    if (c == '.') {
      parts.push_back(part.substr(0, part.find('[')));
      part.clear();
    } else {
      part += c;
    }
  }
  for (auto p = parts.rbegin(); p != parts.rend(); ++p)
    for (const auto& [suffix, unit] : kSuffixes) {
      const std::size_t n = std::char_traits<char>::length(suffix);
      if (p->size() > n && p->compare(p->size() - n, n, suffix) == 0) return unit;
    }
  return "";
}

void write_sweep_tables(const dem::Sweep& sweep, const std::vector<RunRecord>& records,
                        const std::vector<ordered_json>& summaries, const fs::path& dir) {
  const std::size_t n = sweep.runs.size();
  std::vector<Column> columns;
  // The run, its varied values, how it ended.
  Column id{"run", "", {}};
  for (const dem::SweepRun& r : sweep.runs) id.cells.push_back(text_cell(r.id));
  columns.push_back(std::move(id));
  std::map<std::string, bool> taken{{"run", true}, {"status", true}, {"exit_code", true}};
  for (std::size_t k = 0; k < sweep.vary_keys.size(); ++k) {
    Column c{sweep.vary_keys[k], "", {}};
    for (const dem::SweepRun& r : sweep.runs) c.cells.push_back(yaml_cell(r.values[k]));
    c.unit = unit_for(c.key, c.numeric());
    taken[c.key] = true;
    columns.push_back(std::move(c));
  }
  Column status{"status", "", {}}, exit_code{"exit_code", "1", {}};
  for (const RunRecord& r : records) {
    status.cells.push_back(text_cell(r.status.empty() ? "pending" : r.status));
    exit_code.cells.push_back(r.status.empty() ? Cell{} : count_cell(static_cast<std::size_t>(r.exit_code)));
  }
  columns.push_back(std::move(status));
  columns.push_back(std::move(exit_code));
  const std::size_t first_summary = columns.size();

  // Every scalar of every summary; a key that is also a column above gets a "summary." prefix.
  std::vector<std::vector<std::pair<std::string, Cell>>> flat(n);
  for (std::size_t r = 0; r < n; ++r)
    if (!summaries[r].is_null()) flatten(summaries[r], "", flat[r]);
  for (const std::string& key : merged_keys(flat)) {
    Column c{taken.count(key) ? "summary." + key : key, "", std::vector<Cell>(n)};
    for (std::size_t r = 0; r < n; ++r)
      for (const auto& [k, cell] : flat[r])
        if (k == key) c.cells[r] = cell;
    c.unit = unit_for(key, c.numeric());
    columns.push_back(std::move(c));
  }
  write_csv(dir / "results.csv", columns, n);
  write_results_h5(dir / "results.h5", columns);

  // table.csv: the runs grouped by their non-replicate varied values, in order of appearance.
  std::vector<std::vector<std::size_t>> groups;
  std::map<std::vector<std::string>, std::size_t> group_of;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<std::string> key;
    for (std::size_t k : sweep.group_keys) key.push_back(sweep.runs[r].values[k]);
    auto [it, fresh] = group_of.emplace(key, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(r);
  }
  std::vector<Column> table;
  for (std::size_t k : sweep.group_keys) {
    Column c = columns[1 + k];
    c.cells.clear();
    for (const auto& g : groups) c.cells.push_back(columns[1 + k].cells[g.front()]);
    table.push_back(std::move(c));
  }
  Column runs{"runs", "1", {}}, done{"done", "1", {}}, failed{"failed", "1", {}};
  for (const auto& g : groups) {
    std::size_t d = 0, f = 0;
    for (std::size_t r : g) {
      d += records[r].status == "done";
      f += records[r].status == "failed";
    }
    runs.cells.push_back(count_cell(g.size()));
    done.cells.push_back(count_cell(d));
    failed.cells.push_back(count_cell(f));
  }
  table.push_back(std::move(runs));
  table.push_back(std::move(done));
  table.push_back(std::move(failed));
  for (std::size_t c = first_summary; c < columns.size(); ++c) {
    const Column& src = columns[c];
    if (!src.numeric()) continue;
    Column mean{src.key + ".mean", src.unit, {}}, sd{src.key + ".sd", src.unit, {}}, count{src.key + ".count", "1", {}};
    for (const auto& g : groups) {
      std::vector<double> x;
      for (std::size_t r : g)
        if (src.cells[r].present) x.push_back(src.cells[r].number);
      const MeanSd ms = mean_and_sd(x);
      mean.cells.push_back(number_cell(ms.mean));
      sd.cells.push_back(number_cell(ms.sd));
      count.cells.push_back(count_cell(x.size()));
    }
    table.push_back(std::move(mean));
    table.push_back(std::move(sd));
    table.push_back(std::move(count));
  }
  write_csv(dir / "table.csv", table, groups.size());

  // timings.csv: what differs between executions of the same runs.
  std::vector<Column> timing;
  Column t_run{"run", "", {}}, t_status{"status", "", {}}, t_wall{"wall", "s", {}}, t_resumed{"resumed", "", {}},
      t_host{"host", "", {}}, t_rank{"rank", "1", {}}, t_threads{"threads", "1", {}}, t_it{"iterations", "1", {}},
      t_rate{"iterations_per_s", "1/s", {}}, t_utc{"finished_utc", "", {}};
  std::ostringstream fail;
  fail << "run,exit_code [1],message,log\n";
  for (std::size_t r = 0; r < n; ++r) {
    const RunRecord& rec = records[r];
    const bool ended = !rec.status.empty();
    t_run.cells.push_back(text_cell(sweep.runs[r].id));
    t_status.cells.push_back(text_cell(ended ? rec.status : "pending"));
    t_wall.cells.push_back(ended ? number_cell(rec.wall_s) : Cell{});
    t_resumed.cells.push_back(text_cell(ended ? (rec.resumed ? "true" : "false") : ""));
    t_host.cells.push_back(text_cell(rec.host));
    t_rank.cells.push_back(ended ? count_cell(static_cast<std::size_t>(rec.rank)) : Cell{});
    t_threads.cells.push_back(ended ? count_cell(static_cast<std::size_t>(rec.threads)) : Cell{});
    const bool has_iterations = summaries[r].is_object() && summaries[r].contains("iterations") &&
                                summaries[r]["iterations"].is_number();
    const double it = has_iterations ? summaries[r]["iterations"].get<double>() : kNone;
    t_it.cells.push_back(number_cell(it));
    // A resumed run's wall time covers only its last part: no rate.
    t_rate.cells.push_back(number_cell(has_iterations && rec.wall_s > 0 && !rec.resumed ? it / rec.wall_s : kNone));
    t_utc.cells.push_back(text_cell(rec.finished_utc));
    if (rec.status == "failed")
      fail << csv_field(rec.id) << ',' << rec.exit_code << ',' << csv_field(rec.message) << ','
           << csv_field((fs::path("runs") / rec.id / "run.log").string()) << '\n';
  }
  for (Column* c : {&t_run, &t_status, &t_wall, &t_resumed, &t_host, &t_rank, &t_threads, &t_it, &t_rate, &t_utc})
    timing.push_back(std::move(*c));
  write_csv(dir / "timings.csv", timing, n);
  write_file_atomically(dir / "failures.csv", fail.str());
}

}  // namespace thermodem
