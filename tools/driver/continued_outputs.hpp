// The files a continued run appends to (timeseries.csv, history.csv) as another version of
// thermodem left them: `resume` and `sweep` look at their headers before anything runs, so that
// a run whose columns this version does not write stops at once, not when its rows are read
// back at the end (write_csv_as_hdf5).
#pragma once

#include "thermodem/scenario/scenario.hpp"

#include <filesystem>
#include <string>

namespace thermodem {

// Why this version cannot continue the outputs in `dir`: the first of its timeseries.csv.partial
// and timeseries.csv (with `timeseries`), history.csv.partial and history.csv (with `history`)
// whose header is not the one this version writes for `sc`, named with its header, this
// version's and the columns that differ. Empty when each such file is this version's, or absent.
std::string foreign_outputs(const std::filesystem::path& dir, const dem::Scenario& sc, bool timeseries, bool history);

}  // namespace thermodem
