// history.csv (and history.h5): the stepper's recorded inputs and outputs of every advance of a
// run's schedule stages.
#pragma once

#include "driver/run_stream.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <cstddef>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace thermodem {

// history.csv: the stepper's recorded inputs and outputs of every advance, in full precision
// (17 digits: the text gives the bits back), one row per advance of every schedule stage.
class HistoryLog {
 public:
  explicit HistoryLog(const std::filesystem::path& file) : stream_(file) {}
  RunStream& stream() { return stream_; }
  void add(std::size_t stage, const dem::HistoryRecord& r) {
    if (!stream_.started()) stream_.append(header());
    const dem::StepperOutputs& o = r.outputs;
    std::ostringstream s;
    s << std::setprecision(17) << stage << ',' << r.master_dt_s << ',' << r.input_T_K << ',' << o.master_time_s << ','
      << o.iteration << ',' << o.T_K << ',' << o.sigma_Pa[0] << ',' << o.sigma_Pa[1] << ',' << o.sigma_Pa[2] << ','
      << o.eps[0] << ',' << o.eps[1] << ',' << o.eps[2] << ',' << o.broken_bonds << ','
      << o.crack_area_density_per_m << ',' << o.bonds << ','
      << r.input_eps[0] << ',' << r.input_eps[1] << ',' << r.input_eps[2] << '\n';
    stream_.append(s.str());
  }
  // history.csv from history.csv.partial, and history.h5 with the same rows.
  void commit() {
    if (!stream_.started()) return;
    stream_.commit();
    write_csv_as_hdf5(stream_.target(), std::filesystem::path(stream_.target()).replace_extension(".h5"), "history",
                      "thermodem stepper history (the rows of history.csv)", columns());
  }
  static std::string header() {
    std::string h;
    for (const CsvColumn& c : columns()) h += (h.empty() ? "" : ",") + c.csv_name;
    return h + "\n";
  }
  static const std::vector<CsvColumn>& columns() {
    static const std::vector<CsvColumn> c = {
        {"stage", "stage", "1"},
        {"master_dt [s]", "master_dt_s", "s"},
        {"input_T [K]", "input_T_K", "K"},
        {"master time [s]", "master_time_s", "s"},
        {"iteration", "iteration", "1"},
        {"T [K]", "T_K", "K"},
        {"sigma_xx [Pa]", "sigma_xx_Pa", "Pa"},
        {"sigma_yy [Pa]", "sigma_yy_Pa", "Pa"},
        {"sigma_zz [Pa]", "sigma_zz_Pa", "Pa"},
        {"eps_xx [1]", "eps_xx", "1"},
        {"eps_yy [1]", "eps_yy", "1"},
        {"eps_zz [1]", "eps_zz", "1"},
        {"broken_bonds [1]", "broken_bonds", "1"},
        {"crack_area_density [1/m]", "crack_area_density_per_m", "1/m"},
        {"bonds [1]", "bonds", "1"},
        {"input_eps_xx [1]", "input_eps_xx", "1"},
        {"input_eps_yy [1]", "input_eps_yy", "1"},
        {"input_eps_zz [1]", "input_eps_zz", "1"}};
    return c;
  }

 private:
  RunStream stream_;
};

}  // namespace thermodem
