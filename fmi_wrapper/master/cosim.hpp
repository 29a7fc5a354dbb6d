// The bundled master's run: a Co-Simulation FMU driven by a CSV schedule with a fixed
// communication step, every output recorded; FMU states saved, restored and serialized at
// given times. `thermodem cosim` is a thin command line over run_cosim().
#pragma once

#include "master/fmu.hpp"

#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fmi_master {

// A CSV of input values against time: header `time [s],NAME [unit],...` (the unit in brackets
// is optional; time may also be in [min] or [h]); values linear between rows, held outside.
struct InputSchedule {
  std::vector<double> t_s;
  std::vector<std::string> names;            // input names, in column order
  std::vector<std::vector<double>> columns;  // columns[k][row]
  double value(std::size_t column, double t) const;
};
// Throws MasterError naming the file and line.
InputSchedule read_input_schedule(const std::filesystem::path& csv);

struct CosimOptions {
  std::filesystem::path fmu, schedule, out_dir;
  double step_s = 0;
  std::optional<double> stop_s;                            // default: the schedule's last time
  std::vector<std::pair<std::string, std::string>> set;    // NAME=VALUE before initialization
  std::vector<double> save_at;                             // GetFMUstate at these times
  std::vector<double> restore_at;                          // SetFMUstate (the latest saved) at these times
  std::vector<std::pair<double, std::filesystem::path>> serialize_at;  // serialized state to FILE
  std::optional<std::filesystem::path> restore_from;       // start from a serialized state (FILE + FILE.time)
  bool inputs_at_step_end = true;  // inputs of step [t, t+h] from the schedule at t+h (else at t)
  bool logging = false;            // the FMU's debug logging, echoed to `log`
};

struct CosimResult {
  std::size_t steps = 0, rows = 0;
  double end_time_s = 0;
};

// Runs the co-simulation; writes out_dir/outputs.csv (time, the inputs given, every output,
// units in the header). Progress and events go to `log`. Throws MasterError.
CosimResult run_cosim(const CosimOptions& options, std::ostream& log);

}  // namespace fmi_master
