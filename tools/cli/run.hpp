// `thermodem run`: a scenario's sample, stages, time series and summary.
#pragma once

#include "scenario/scenario.hpp"

#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

namespace thermodem {

struct RunOptions {
  std::filesystem::path out_dir;  // created if missing
  int threads = -1;               // -1: the scenario's setting
  bool quiet = false;             // no result lines on stdout
};

// Builds or loads the scenario's sample (with a progress line) and its statistics, then
// places the scenario's inclusions (sample.inclusions) if any; their report goes to
// `inclusions` when given (left empty without sample.inclusions).
dem::SampleGeometry obtain_sample(const dem::Scenario& scenario, dem::SampleStats& stats,
                                  std::optional<dem::InclusionReport>* inclusions = nullptr);

// Runs every stage; writes timeseries.csv and summary.json into out_dir; returns the summary.
nlohmann::json run_scenario(const dem::Scenario& scenario, const RunOptions& options);

}  // namespace thermodem
