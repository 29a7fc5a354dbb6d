// The tables of a sweep's folder (`thermodem sweep`, DESIGN §6):
//   results.csv, results.h5  a row per run in the sweep's order: its id, its varied values,
//                            status and exit code, then every scalar of its summary.json
//                            (nested keys joined by dots, list items by their index)
//   table.csv                a row per group of runs that differ only in their replicate keys
//                            (seed): per numeric column its mean, standard deviation and count
//   timings.csv              what varies from one execution to the next: wall times, hosts
//   failures.csv             the failed runs, their exit codes and messages
// results.csv and table.csv depend only on the runs' scenarios and summaries, so they are the
// same bytes whatever the job count, the order the runs finished in, or how often the sweep
// was interrupted and run again. A column's unit, in the header, is named by its key
// (`E_M_Pa` [Pa], `alpha_M_per_K.mean` [1/K], `L_start_m.x` [m]); a number whose key names
// none is a count or a ratio [1].
#pragma once

#include "driver/sweep_runs.hpp"
#include "thermodem/scenario/sweep.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace thermodem {

// The unit a key names by the suffix of its last part that has one ("Pa", "1/K", "K", "m",
// "s", "kg/m3", "m/s", "J", "N"), or "" when none does.
std::string unit_of_key(const std::string& dotted_key);

// table.csv's mean and sample standard deviation (n - 1) of `x`, NaN where undefined (no
// value; one value for the sd). Two passes, the mean taken as the first value plus the mean
// offset from it: values that are all the same give that value and an sd of exactly 0.
struct MeanSd {
  double mean, sd;
};
MeanSd mean_and_sd(const std::vector<double>& x);

// Writes the five tables into `dir`, each atomically. runs[i], records[i] and summaries[i]
// belong together; a record with an empty status is a run not finished yet ("pending"); a
// summary is null unless its run is done.
void write_sweep_tables(const dem::Sweep& sweep, const std::vector<RunRecord>& records,
                        const std::vector<nlohmann::ordered_json>& summaries, const std::filesystem::path& dir);

}  // namespace thermodem
