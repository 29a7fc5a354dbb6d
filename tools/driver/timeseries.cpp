#include "driver/timeseries.hpp"

#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string_view>

namespace thermodem {

namespace {

// The numeric columns after `iteration`, `time` and `stage`: name and unit, the one source of
// the CSV header and the HDF5 datasets.
struct Column {
  const char* name;
  const char* unit;
};
constexpr Column kColumns[] = {
    {"T", "K"},          {"L_x", "m"},          {"L_y", "m"},          {"L_z", "m"},
    {"eps_xx", "1"},     {"eps_yy", "1"},       {"eps_zz", "1"},       {"sigma_xx", "Pa"},
    {"sigma_yy", "Pa"},  {"sigma_zz", "Pa"},    {"alpha_Mx", "1/K"},   {"alpha_My", "1/K"},
    {"alpha_Mz", "1/K"}, {"E_M", "Pa"},         {"nu_M", "1"},         {"kinetic_energy", "J"},
    {"broken_bonds", "1"},   {"crack_area_density", "1/m"}, {"dissipated_crack_area_density", "1/m"}};
constexpr std::size_t kBrokenColumn = 16;  // written as an integer
constexpr std::size_t kNumeric = sizeof kColumns / sizeof kColumns[0];
static_assert(std::string_view(kColumns[kBrokenColumn].name) == "broken_bonds");

// A scenario with a thermal stage: after kColumns.
constexpr Column kThermalColumns[] = {{"t", "s"}, {"T_mean", "K"}, {"T_min", "K"}, {"T_max", "K"}};

// The file's columns as written: iteration, time, stage (text), then kColumns (and kThermalColumns).
std::vector<CsvColumn> csv_columns(bool thermal) {
  std::vector<CsvColumn> c = {{"iteration", "iteration", "1"}, {"time [s]", "time", "s"}, {"stage", "stage", "", true}};
  for (const Column& k : kColumns)
    c.push_back({std::string(k.name) + " [" + k.unit + "]", k.name, k.unit});
  if (thermal)
    for (const Column& k : kThermalColumns) c.push_back({std::string(k.name) + " [" + k.unit + "]", k.name, k.unit});
  return c;
}

}  // namespace

TimeSeries::TimeSeries(const std::filesystem::path& file, std::size_t every, bool thermal)
    : stream_(file), every_(every ? every : 1), thermal_(thermal) {}

std::string TimeSeries::header(bool thermal) {
  std::string header;
  for (const CsvColumn& c : csv_columns(thermal)) header += (header.empty() ? "" : ",") + c.csv_name;
  return header;
}

void TimeSeries::start() {
  stream_.start();
  stream_.append(header(thermal_) + "\n");
}

void TimeSeries::begin_stage(const dem::Engine& engine, const std::string& stage) {
  stage_ = stage;
  L_start_ = dem::probe_box(engine).length;
  T_start_ = engine.temperature();
  write_row(engine, stage);
  if (snapshots_) snapshots_->maybe_write(engine, true);
}

void TimeSeries::resume_stage(const std::string& stage, const dem::Vec3& length_start, double T_start_K) {
  stage_ = stage;
  L_start_ = length_start;
  T_start_ = T_start_K;
}

void TimeSeries::observe(const dem::Engine& engine, const char* stage) {
  if (engine.iteration() % every_ == 0) write_row(engine, stage);
  if (snapshots_) snapshots_->maybe_write(engine);
}

void TimeSeries::commit() {
  stream_.commit();
  write_csv_as_hdf5(stream_.target(), std::filesystem::path(stream_.target()).replace_extension(".h5"), "timeseries",
                    "thermodem time series (the rows of timeseries.csv)", csv_columns(thermal_));
}

void TimeSeries::write_row(const dem::Engine& engine, const std::string& stage) {
  probe_ = dem::probe_box(engine);
  strain_ = dem::strain_from(probe_, L_start_);
  constexpr double none = std::numeric_limits<double>::quiet_NaN();  // an empty CSV field
  const double dT = engine.temperature() - T_start_;
  const bool alpha = stage_ == "dilatometry" && dT != 0;
  const bool tensile = stage_ == "tensile" && strain_.x() != 0;
  const double row[kNumeric] = {engine.temperature(),
                                probe_.length.x(),
                                probe_.length.y(),
                                probe_.length.z(),
                                strain_.x(),
                                strain_.y(),
                                strain_.z(),
                                probe_.stress.x(),
                                probe_.stress.y(),
                                probe_.stress.z(),
                                alpha ? strain_.x() / dT : none,
                                alpha ? strain_.y() / dT : none,
                                alpha ? strain_.z() / dT : none,
                                tensile ? probe_.stress.x() / strain_.x() : none,
                                tensile ? -0.5 * (strain_.y() + strain_.z()) / strain_.x() : none,
                                engine.kinetic_energy(),
                                static_cast<double>(engine.broken_bonds()),
                                engine.crack_area_density(),
                                engine.dissipated_crack_area_density()};
  const double time_s = engine.iteration() * engine.time_step();
  std::ostringstream o;
  o.precision(17);
  o << engine.iteration() << ',' << time_s << ',' << stage;
  for (std::size_t c = 0; c < kNumeric; ++c) {
    o << ',';
    if (!std::isnan(row[c])) {
      if (c == kBrokenColumn) o << engine.broken_bonds();  // an integer, written as one
      else o << row[c];
    }
  }
  if (thermal_) {
    const std::vector<double>& T = engine.temperature_field();
    const auto [lo, hi] = T.empty() ? std::pair{engine.temperature(), engine.temperature()}
                                    : std::pair{*std::min_element(T.begin(), T.end()), *std::max_element(T.begin(), T.end())};
    o << ',';
    if (!std::isnan(thermal_time_s_)) o << thermal_time_s_;
    o << ',' << engine.temperature() << ',' << lo << ',' << hi;
  }
  o << '\n';
  stream_.append(o.str());
  if (snapshots_) snapshots_->maybe_write(engine);
}

}  // namespace thermodem
