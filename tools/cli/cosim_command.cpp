// `thermodem cosim FMU --schedule SCHEDULE.csv --step H --out DIR`: the bundled FMI master.
// Loads any Co-Simulation FMU (FMI 2.0 or 3.0, from its modelDescription.xml) with dlopen
// after unzipping it to a temporary folder, drives its inputs from the CSV columns named like
// them, records every output to DIR/outputs.csv, and saves, restores and serializes FMU states
// at given times (fmi_wrapper/master/).
#include "cli/commands.hpp"

#include "master/cosim.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>

namespace thermodem {

void add_cosim_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("cosim", "drive a Co-Simulation FMU (FMI 2 or 3) from a CSV schedule");
  auto o = std::make_shared<fmi_master::CosimOptions>();
  auto fmu = std::make_shared<std::string>(), schedule = std::make_shared<std::string>(),
       out = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto serialize = std::make_shared<std::vector<std::string>>();
  auto restore_from = std::make_shared<std::string>();
  auto stop = std::make_shared<double>(0);
  auto at_start = std::make_shared<bool>(false);
  cmd->add_option("fmu", *fmu, "the .fmu archive")->required();
  cmd->add_option("--schedule", *schedule, "CSV: `time [s]` and columns named like the FMU's inputs (`T [K]`)")
      ->required();
  cmd->add_option("--step", o->step_s, "communication step [s]")->required();
  cmd->add_option("--out", *out, "output folder (outputs.csv)")->required();
  cmd->add_option("--stop", *stop, "stop time [s] (default: the schedule's last time)");
  cmd->add_option("--set", *sets, "NAME=VALUE: a parameter or input before initialization (repeatable)");
  cmd->add_option("--save-state-at", o->save_at, "get the FMU state at time t [s] (repeatable)");
  cmd->add_option("--restore-at", o->restore_at, "set the last saved FMU state back at time t [s] (repeatable)");
  cmd->add_option("--serialize-at", *serialize, "t FILE: serialize the FMU state at t [s] into FILE (and FILE.time)")
      ->expected(2)->take_all();
  cmd->add_option("--restore-from", *restore_from, "start from a serialized state FILE (its master time in FILE.time)");
  cmd->add_flag("--inputs-at-step-start", *at_start,
                "inputs of a step from the schedule at its start (default: at its end, as `thermodem run` does)");
  cmd->add_flag("--log", o->logging, "turn on the FMU's debug logging and print every message");
  cmd->callback([&exit_code, o, fmu, schedule, out, sets, serialize, restore_from, stop, at_start, cmd] {
    exit_code = guarded([&] {
      o->fmu = *fmu;
      o->schedule = *schedule;
      o->out_dir = *out;
      if (cmd->count("--stop")) o->stop_s = *stop;
      o->inputs_at_step_end = !*at_start;
      for (const std::string& s : *sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set " + s + ": expected NAME=VALUE");
        o->set.emplace_back(s.substr(0, eq), s.substr(eq + 1));
      }
      for (std::size_t k = 0; k + 1 < serialize->size(); k += 2) {
        const std::string& t = (*serialize)[k];
        std::size_t used = 0;
        double at = 0;
        try {
          at = std::stod(t, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != t.size() || !std::isfinite(at) || at < 0)
          throw std::invalid_argument("--serialize-at " + t + " " + (*serialize)[k + 1] +
                                      ": expected a master time t >= 0 [s], then a FILE");
        o->serialize_at.emplace_back(at, (*serialize)[k + 1]);
      }
      if (!restore_from->empty()) o->restore_from = *restore_from;
      fmi_master::CosimResult r;
      try {
        r = fmi_master::run_cosim(*o, std::cout);
      } catch (const fmi_master::MasterInputError& e) {
        throw std::invalid_argument(e.what());  // bad input: exit 2 (guarded)
      }
      std::cout << r.steps << " steps to t = " << r.end_time_s << " s; outputs in " << (o->out_dir / "outputs.csv").string()
                << "\n";
    });
  });
}

}  // namespace thermodem
