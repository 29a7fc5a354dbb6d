// thermodem cosim's inputs: its CSV schedule in every form spreadsheets and editors write
// (tests/support/csv_forms.hpp, the same forms the scenario's schedule reader takes), and a
// damaged or foreign --restore-from state, which is bad input (exit 2), not a failed run.
#include "fmi/fmi_support.hpp"
#include "master/cosim.hpp"
#include "support/cli.hpp"
#include "support/csv_forms.hpp"

#include <fstream>

using namespace fmi_test;
using Catch::Contains;

TEST_CASE("cosim schedules: each CSV form reads to the same inputs", "[fmi][csv]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-csv-forms");
  for (const auto& [form, text] : dem::testing::schedule_csv_forms()) {
    INFO(form);
    dem::testing::write_text(dir / "s.csv", text);
    const fmi_master::InputSchedule s = fmi_master::read_input_schedule(dir / "s.csv");
    REQUIRE(s.names == std::vector<std::string>{"T"});
    REQUIRE(s.t_s == std::vector<double>{0, 4300});
    CHECK(s.columns[0] == std::vector<double>{723.15, 293.15});
  }
  // An inline comment after the last value of a row with more columns, and Celsius.
  dem::testing::write_text(dir / "c.csv", "time [min],T [C],eps_xx_imposed [1]\n0,450,0 # start\n"
                                          "30,20,1e-4   # the turning point, 20 C\n");
  const fmi_master::InputSchedule c = fmi_master::read_input_schedule(dir / "c.csv");
  CHECK(c.t_s == std::vector<double>{0, 1800});
  CHECK(c.columns[1] == std::vector<double>{0, 1e-4});
  dem::testing::write_text(dir / "bad.csv", "time [s],T [K]\n0,723.15\n10,hot # not a number\n");
  CHECK_THROWS_WITH(fmi_master::read_input_schedule(dir / "bad.csv"), Contains(":3: 'hot' is not a finite number"));
}

TEST_CASE("cosim --restore-from a damaged or foreign state file is bad input: exit 2 naming the file", "[fmi]") {
  const fs::path dir = dem::testing::scratch_dir("fmi-restore-bad");
  dem::testing::write_text(dir / "cooling.csv", "time [s],T [K]\n0,723.15\n60,703.15\n");
  const std::string common = " --schedule cooling.csv --step 30 --set scenario=" + kSmallScenario +
                             " --set max_dT_per_iteration=0.5 --set relax_max_iterations=50";
  const std::string fmu = "cosim '" + kFmu2.string() + "'" + common;
  const auto a = dem::testing::run_cli(fmu + " --out a --serialize-at 30 state.bin", dir);
  INFO(a.out << a.err);
  REQUIRE(a.exit_code == 0);
  std::string bytes = dem::testing::slurp(dir / "state.bin");
  REQUIRE(bytes.size() > 1000);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  dem::testing::write_text(dir / "damaged.bin", bytes);
  fs::copy_file(dir / "state.bin.time", dir / "damaged.bin.time");
  dem::testing::write_text(dir / "foreign.bin", "time [s],T [K]\n0,1\n");
  fs::copy_file(dir / "state.bin.time", dir / "foreign.bin.time");
  for (const char* file : {"damaged.bin", "foreign.bin"}) {
    const auto r = dem::testing::run_cli(fmu + " --out b --restore-from " + file, dir);
    INFO(r.out << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("thermodem: error: --restore-from " + std::string(file) + ": the FMU does not read this state"));
  }
  // The good one still restores.
  const auto ok = dem::testing::run_cli(fmu + " --out c --restore-from state.bin", dir);
  INFO(ok.out << ok.err);
  CHECK(ok.exit_code == 0);
}
