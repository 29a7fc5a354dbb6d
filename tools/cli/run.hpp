// `thermodem run`: a scenario's sample, stages, time series and summary.
#pragma once

#include "scenario/scenario.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace thermodem {

struct RunOptions {
  std::filesystem::path out_dir;  // created if missing
  int threads = -1;               // -1: the scenario's setting
  bool quiet = false;             // no result lines on stdout
};

// Builds or loads the scenario's sample (with a progress line) and its statistics.
dem::SampleGeometry obtain_sample(const dem::Scenario& scenario, dem::SampleStats& stats);

// Runs every stage; writes timeseries.csv and summary.json into out_dir; returns the summary.
nlohmann::json run_scenario(const dem::Scenario& scenario, const RunOptions& options);

}  // namespace thermodem
