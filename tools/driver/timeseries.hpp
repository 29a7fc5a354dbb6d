// timeseries.csv: one row every N iterations, units in the header, appended as the run goes
// (a RunStream: timeseries.csv.partial until the run ends); at commit() the same rows as
// timeseries.h5 (one dataset per column, units as attributes). Strains and the derived
// alpha_M, E_M and nu_M are relative to the start of the current stage.
#pragma once

#include "driver/run_stream.hpp"
#include "driver/snapshots.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/probes/probes.hpp"

#include <limits>
#include <string>

namespace thermodem {

class TimeSeries {
 public:
  // `thermal`: the rows end with the thermal columns t [s] (a thermal stage's time, empty
  // elsewhere), T_mean, T_min, T_max [K] (the temperature field's, or the uniform T).
  TimeSeries(const std::filesystem::path& file, std::size_t every, bool thermal = false);

  // A new file with its header (else stream().restore() continues one).
  void start();
  // The header line (no newline) of a run's file, with the thermal columns or without.
  static std::string header(bool thermal);
  RunStream& stream() { return stream_; }

  // Records the reference state of a new stage and writes its first row.
  void begin_stage(const dem::Engine& engine, const std::string& stage);
  // Continues a stage begun before a checkpoint: its reference, no row.
  void resume_stage(const std::string& stage, const dem::Vec3& length_start, double T_start_K);
  // Called every iteration; writes a row every `every` iterations.
  void observe(const dem::Engine& engine, const char* stage);
  // Writes a row now (a schedule stage writes one per advance).
  void write(const dem::Engine& engine, const std::string& stage) { write_row(engine, stage); }
  // timeseries.csv from the partial file, then timeseries.h5 from its rows.
  void commit();
  // Snapshots written along the rows: at each stage start, then as they fall due.
  void attach(Snapshots& s) { snapshots_ = &s; }
  // The thermal stage's time for the next rows; NaN outside a thermal stage.
  void set_thermal_time(double t_s) { thermal_time_s_ = t_s; }

  const dem::BoxProbe& last_probe() const { return probe_; }
  dem::Vec3 stage_strain() const { return strain_; }

 private:
  void write_row(const dem::Engine& engine, const std::string& stage);

  RunStream stream_;
  std::size_t every_;
  std::string stage_;
  dem::Vec3 L_start_ = dem::Vec3::Ones();
  double T_start_ = 0;
  dem::BoxProbe probe_{};
  dem::Vec3 strain_ = dem::Vec3::Zero();
  Snapshots* snapshots_ = nullptr;
  bool thermal_ = false;
  double thermal_time_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace thermodem
