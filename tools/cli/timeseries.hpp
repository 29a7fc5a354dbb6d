// timeseries.csv: one row every N iterations, units in the header; at commit() the same rows
// as timeseries.h5 (one dataset per column, units as attributes). Strains and the derived
// alpha_M, E_M and nu_M are relative to the start of the current stage.
#pragma once

#include "cli/atomic_file.hpp"
#include "cli/snapshots.hpp"
#include "engine/engine.hpp"
#include "probes/probes.hpp"

#include <string>
#include <vector>

namespace thermodem {

class TimeSeries {
 public:
  TimeSeries(const std::filesystem::path& file, std::size_t every);

  // Records the reference state of a new stage and writes its first row.
  void begin_stage(const dem::Engine& engine, const std::string& stage);
  // Called every iteration; writes a row every `every` iterations.
  void observe(const dem::Engine& engine, const char* stage);
  // Writes a row now (a schedule stage writes one per advance).
  void write(const dem::Engine& engine, const std::string& stage) { write_row(engine, stage); }
  void commit();
  // Snapshots written along the rows: at each stage start, then as they fall due.
  void attach(Snapshots& s) { snapshots_ = &s; }

  const dem::BoxProbe& last_probe() const { return probe_; }
  dem::Vec3 stage_strain() const { return strain_; }

 private:
  void write_row(const dem::Engine& engine, const std::string& stage);

  AtomicFile file_;
  std::filesystem::path h5_file_;
  std::size_t every_;
  std::string stage_;
  dem::Vec3 L_start_ = dem::Vec3::Ones();
  double T_start_ = 0;
  dem::BoxProbe probe_{};
  dem::Vec3 strain_ = dem::Vec3::Zero();
  // The rows, column by column, for timeseries.h5.
  std::vector<double> iteration_, time_;
  std::vector<std::vector<double>> columns_;
  std::vector<std::string> stages_;
  Snapshots* snapshots_ = nullptr;
};

}  // namespace thermodem
