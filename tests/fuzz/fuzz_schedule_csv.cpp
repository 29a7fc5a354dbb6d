// Fuzz target: the two schedule CSV readers. The same bytes go to the scenario's reader
// (dem::read_schedule_file: `thermodem branch`, a schedule stage's `file:`) and to the FMI
// master's (fmi_master::read_input_schedule: `thermodem cosim --schedule`); a schedule the
// master accepts is then interpolated as cosim does.
#include "fuzz_support.hpp"

#include "master/cosim.hpp"
#include "thermodem/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static thermodem::fuzz::ScratchFile file("schedule.csv");
  const auto& path = file.write(data, size);
  try {
    const dem::ScheduleStage s = dem::read_schedule_file(path);
    (void)s;
  } catch (const dem::ScenarioError&) {
  }
  try {
    const fmi_master::InputSchedule s = fmi_master::read_input_schedule(path);
    const double t0 = s.t_s.front(), t1 = s.t_s.back();
    for (std::size_t c = 0; c < s.columns.size(); ++c)
      for (double t : {t0 - 1, t0, 0.5 * t0 + 0.5 * t1, t1, t1 + 1}) (void)s.value(c, t);
  } catch (const fmi_master::MasterError&) {
  }
  return 0;
}
