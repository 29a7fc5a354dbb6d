#include "master/cosim.hpp"

#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/core/csv_text.hpp"
#include "thermodem/core/master_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace fmi_master {
namespace fs = std::filesystem;

namespace {

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// "T [K]" -> ("T", "K"); "T" -> ("T", "")
std::pair<std::string, std::string> name_and_unit(const std::string& h) {
  const auto open = h.find('[');
  if (open == std::string::npos) return {trim(h), ""};
  const auto close = h.find(']', open);
  return {trim(h.substr(0, open)), trim(h.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1))};
}

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

}  // namespace

double InputSchedule::value(std::size_t c, double t) const {
  const std::vector<double>& v = columns[c];
  if (t <= t_s.front()) return v.front();
  for (std::size_t k = 1; k < t_s.size(); ++k)
    if (t <= t_s[k]) return v[k - 1] + (v[k] - v[k - 1]) * ((t - t_s[k - 1]) / (t_s[k] - t_s[k - 1]));
  return v.back();
}

InputSchedule read_input_schedule(const fs::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw MasterInputError(csv.string() + ": cannot read the schedule");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::vector<dem::CsvRow> rows;
  try {
    rows = dem::csv_rows(text);  // what spreadsheets and editors write (csv_text.hpp)
  } catch (const std::invalid_argument& e) {
    throw MasterInputError(csv.string() + ": " + e.what());
  }
  if (rows.empty() || rows.front().cells.size() < 2)
    throw MasterInputError(csv.string() + ": a header `time [s],NAME [unit],...` is needed");
  const std::vector<std::string>& header = rows.front().cells;
  const std::string at_header = csv.string() + ":" + std::to_string(rows.front().line) + ": ";
  const auto [tname, tunit] = name_and_unit(header[0]);
  if (tname != "time") throw MasterInputError(at_header + "the first column must be `time [s]`, got '" + header[0] + "'");
  double t_scale = 1;
  if (tunit == "min") t_scale = 60;
  else if (tunit == "h") t_scale = 3600;
  else if (!tunit.empty() && tunit != "s") throw MasterInputError(csv.string() + ": time unit '" + tunit + "' (s, min or h)");
  InputSchedule s;
  std::vector<double> offset(header.size(), 0.0);
  for (std::size_t k = 1; k < header.size(); ++k) {
    auto [n, u] = name_and_unit(header[k]);
    if (n.empty()) throw MasterInputError(csv.string() + ": column " + std::to_string(k + 1) + " has no name");
    if (n == "T" && u == "C") offset[k] = 273.15;
    s.names.push_back(n);
  }
  s.columns.resize(s.names.size());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& cells = rows[r].cells;
    const std::string at = csv.string() + ":" + std::to_string(rows[r].line) + ": ";
    if (cells.size() != header.size())
      throw MasterInputError(at + std::to_string(cells.size()) + " values, the header has " +
                             std::to_string(header.size()));
    std::vector<double> row;
    for (const std::string& c : cells) {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(c, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != c.size() || !std::isfinite(x))
        throw MasterInputError(at + "'" + c + "' is not a finite number");
      row.push_back(x);
    }
    const double t = row[0] * t_scale;
    if (!s.t_s.empty() && !(t > s.t_s.back()))
      throw MasterInputError(at + "`time` " + num(t) + " s after " + num(s.t_s.back()) + " s: times must increase strictly");
    s.t_s.push_back(t);
    for (std::size_t k = 1; k < row.size(); ++k) s.columns[k - 1].push_back(row[k] + offset[k]);
  }
  if (s.t_s.size() < 2) throw MasterInputError(csv.string() + ": at least two rows are needed");
  return s;
}

namespace {

void check(Instance& in, Status s, const std::string& what) {
  if (s >= kError)
    throw MasterError(what + " failed (" + status_name(s) + "): " + in.last_error());
}

// The names of md's variables of the given causalities, comma-separated.
std::string names_of(const ModelDescription& md, std::initializer_list<const char*> causalities) {
  std::string out;
  for (const ModelVariable& v : md.variables)
    for (const char* c : causalities)
      if (v.causality == c) out += (out.empty() ? "" : ", ") + v.name;
  return out.empty() ? "none" : out;
}

// The model's variables the schedule's columns name: numeric inputs, in column order.
std::vector<const ModelVariable*> schedule_inputs(const CosimOptions& o, const ModelDescription& md,
                                                  const InputSchedule& schedule) {
  std::vector<const ModelVariable*> inputs;  // per schedule column
  for (const std::string& n : schedule.names) {
    const ModelVariable* v = md.find(n);
    if (!v || v->causality != "input")
      throw MasterInputError(o.schedule.string() + ": column '" + n + "' is not an input of " + md.model_name + " (" +
                             o.fmu.string() + (v ? ": it is its " + v->causality + " " + n : std::string(": no such variable")) +
                             "); expected a column named like one of its inputs: " + names_of(md, {"input"}));
    if (v->type != VarType::real && v->type != VarType::integer)
      throw MasterInputError(o.schedule.string() + ": column '" + n + "': input " + n + " of " + md.model_name +
                             " is not numeric (Real or Integer expected)");
    inputs.push_back(v);
  }
  return inputs;
}

// The model's outputs of a type the master reads, in ModelStructure order.
std::vector<const ModelVariable*> output_variables(const ModelDescription& md) {
  std::vector<const ModelVariable*> outputs;
  for (std::uint32_t r : md.outputs)
    for (const ModelVariable& v : md.variables)
      if (v.vr == r && v.causality == "output" && v.type != VarType::other) {
        outputs.push_back(&v);
        break;
      }
  return outputs;
}

// --set NAME=VALUE: parameters and inputs, before initialization.
void apply_sets(Instance& in, const ModelDescription& md, const CosimOptions& o) {
  for (const auto& [name, value] : o.set) {
    const ModelVariable* v = md.find(name);
    if (!v)
      throw MasterInputError("--set " + name + "=" + value + ": " + md.model_name + " (" + o.fmu.string() +
                             ") has no variable '" + name + "'; its parameters and inputs: " +
                             names_of(md, {"parameter", "input"}));
    if (v->causality != "parameter" && v->causality != "input")
      throw MasterInputError("--set " + name + "=" + value + ": " + name + " is an " + v->causality + " of " +
                             md.model_name + "; only parameters and inputs can be set: " +
                             names_of(md, {"parameter", "input"}));
    try {
      check(in, in.set_from_text(*v, value), "setting " + name);
    } catch (const MasterInputError&) {
      throw;
    } catch (const MasterError& e) {
      throw MasterInputError("--set " + name + "=" + value + ": refused by " + md.model_name + ": " + e.what());
    }
  }
}

// --restore-from FILE: the serialized state set on the instance; returns its master time (FILE.time).
double restore_from_file(Instance& in, const fs::path& file, std::ostream& log) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw MasterInputError("--restore-from " + file.string() + ": cannot read the serialized state");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::ifstream tf(file.string() + ".time");
  double t = 0;
  if (!(tf >> t))
    throw MasterInputError("--restore-from " + file.string() + ": " + file.string() +
                           ".time missing or not a number (the state's master time [s])");
  // A state the FMU refuses is bad input (a damaged or foreign file), not a failed run.
  void* s = nullptr;
  const std::string what = "--restore-from " + file.string() + ": the FMU does not read this state";
  if (in.deserialize_state(bytes, &s) >= kError) throw MasterInputError(what + " (" + in.last_error() + ")");
  if (in.set_state(s) >= kError) {
    in.free_state(&s);
    throw MasterInputError(what + " back (" + in.last_error() + ")");
  }
  in.free_state(&s);
  log << "restored " << file.string() << " (" << bytes.size() << " bytes) at t = " << t << " s\n";
  return t;
}

// outputs.csv's header cell of a variable: its name and unit ([1] for a count or a flag).
std::string column_name(const ModelVariable& v) {
  if (!v.unit.empty()) return v.name + " [" + v.unit + "]";
  if (v.type == VarType::integer || v.type == VarType::boolean) return v.name + " [1]";
  return v.name;
}

// --save-state-at, --serialize-at and --restore-at: what each step's end time triggers, each once.
class StateEvents {
 public:
  StateEvents(const CosimOptions& o, std::ostream& log)
      : o_(o), log_(log), saved_done_(o.save_at.size(), false), serialized_(o.serialize_at.size(), false),
        restored_(o.restore_at.size(), false) {}

  // After a step ending at t; a restore sets t back to the saved state's time.
  void after_step(Instance& in, double& t) {
    for (std::size_t k = 0; k < o_.save_at.size(); ++k)
      if (!saved_done_[k] && dem::same_master_time(t, o_.save_at[k], o_.step_s)) {
        check(in, in.get_state(&saved_), "getting the FMU state");
        saved_t_ = t;
        saved_done_[k] = true;
        log_ << "saved the FMU state at t = " << t << " s\n";
      }
    for (std::size_t k = 0; k < o_.serialize_at.size(); ++k)
      if (!serialized_[k] && dem::same_master_time(t, o_.serialize_at[k].first, o_.step_s)) {
        serialize(in, t, o_.serialize_at[k].second);
        serialized_[k] = true;
      }
    for (std::size_t k = 0; k < o_.restore_at.size(); ++k)
      if (!restored_[k] && dem::same_master_time(t, o_.restore_at[k], o_.step_s)) {
        restored_[k] = true;
        if (!saved_)
          throw MasterInputError("--restore-at " + num(o_.restore_at[k]) +
                                 ": no state saved before it (a --save-state-at time before it expected)");
        check(in, in.set_state(saved_), "restoring the FMU state");
        log_ << "restored the FMU state of t = " << saved_t_ << " s at t = " << t << " s\n";
        t = saved_t_;
      }
  }

  void release(Instance& in) {
    if (saved_) in.free_state(&saved_);
  }

 private:
  void serialize(Instance& in, double t, const fs::path& file) {
    void* s = nullptr;
    check(in, in.get_state(&s), "getting the FMU state");
    std::vector<std::uint8_t> bytes;
    check(in, in.serialize_state(s, bytes), "serializing the FMU state");
    in.free_state(&s);
    dem::write_atomically(file, std::string(bytes.begin(), bytes.end()));
    dem::write_atomically(file.string() + ".time", num(t) + "\n");
    log_ << "serialized the FMU state at t = " << t << " s to " << file.string() << " (" << bytes.size()
         << " bytes)\n";
  }

  const CosimOptions& o_;
  std::ostream& log_;
  void* saved_ = nullptr;
  double saved_t_ = 0;
  std::vector<bool> saved_done_, serialized_, restored_;
};

}  // namespace

CosimResult run_cosim(const CosimOptions& o, std::ostream& log) {
  if (!(o.step_s > 0) || !std::isfinite(o.step_s))
    throw MasterInputError("--step " + num(o.step_s) + ": the communication step must be a finite number of seconds > 0");
  if (o.restore_from && !fs::is_regular_file(*o.restore_from))
    throw MasterInputError("--restore-from " + o.restore_from->string() + ": no such file (a state written by "
                           "--serialize-at expected)");
  const InputSchedule schedule = read_input_schedule(o.schedule);
  std::unique_ptr<Fmu> fmu = Fmu::open(o.fmu);
  const ModelDescription& md = fmu->model();
  const std::vector<const ModelVariable*> inputs = schedule_inputs(o, md, schedule);
  const std::vector<const ModelVariable*> outputs = output_variables(md);

  auto instance = fmu->instantiate("cosim", o.logging, [&](const LogRecord& r) {
    if (o.logging || r.status >= kWarning)
      log << "[" << status_name(r.status) << "] " << r.category << ": " << r.message << "\n";
  });
  Instance& in = *instance;
  apply_sets(in, md, o);

  double t = schedule.t_s.front();
  const double stop = o.stop_s.value_or(schedule.t_s.back());
  // A schedule value the FMU refuses is bad input (exit 2), as is an initialization that fails:
  // a scenario that cannot be built, or inputs the scenario refuses (a face not in convection).
  auto input_check = [&](Status s, const std::string& what) {
    if (s >= kError) throw MasterInputError(what + " refused by " + md.model_name + ": " + in.last_error());
  };
  auto set_inputs = [&](double at) {
    for (std::size_t k = 0; k < inputs.size(); ++k)
      input_check(in.set_from_text(*inputs[k], num(schedule.value(k, at))),
                  o.schedule.string() + ": input " + inputs[k]->name + " = " + num(schedule.value(k, at)) + " at t = " + num(at) + " s");
  };
  set_inputs(t);
  check(in, in.enter_initialization(t, stop), "entering initialization");
  input_check(in.exit_initialization(), "initialization (the scenario, the inputs at t = " + num(t) + " s)");
  if (o.restore_from) t = restore_from_file(in, *o.restore_from, log);

  fs::create_directories(o.out_dir);
  // The rows grow in outputs.csv.partial, which becomes outputs.csv when the run ends well (fsync,
  // rename): a failed or killed run leaves its rows there and never a short outputs.csv.
  const fs::path csv_path = o.out_dir / "outputs.csv", partial = o.out_dir / "outputs.csv.partial";
  std::ofstream csv(partial);
  if (!csv) throw MasterError(partial.string() + ": cannot write");
  csv << "time [s]";
  for (const ModelVariable* v : inputs) csv << ',' << column_name(*v);
  for (const ModelVariable* v : outputs) csv << ',' << column_name(*v);
  csv << '\n';
  CosimResult result;
  std::vector<double> last_inputs(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) last_inputs[k] = schedule.value(k, t);
  auto row = [&]() {
    csv << num(t);
    for (double x : last_inputs) csv << ',' << num(x);
    for (const ModelVariable* v : outputs) {
      std::string text;
      check(in, in.get_as_text(*v, text), "reading " + v->name);
      csv << ',' << text;
    }
    csv << '\n';
    ++result.rows;
  };
  row();

  StateEvents events(o, log);
  while (t < stop && !dem::same_master_time(t, stop, o.step_s)) {
    const double next = dem::next_master_time(t, o.step_s, stop);
    const double at = o.inputs_at_step_end ? next : t;
    for (std::size_t k = 0; k < inputs.size(); ++k) last_inputs[k] = schedule.value(k, at);
    set_inputs(at);
    check(in, in.do_step(t, next - t), "doStep at t = " + num(t) + " s");
    t = next;
    ++result.steps;
    row();
    events.after_step(in, t);
  }
  events.release(in);
  check(in, in.terminate(), "terminating");
  result.end_time_s = t;
  csv.close();
  if (!csv) throw MasterError(partial.string() + ": write failed");
  dem::commit_temporary(partial, csv_path, true);
  return result;
}

}  // namespace fmi_master
