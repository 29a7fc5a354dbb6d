#include "cli/timeseries.hpp"

#include "virtual_tests/virtual_tests.hpp"

namespace thermodem {

TimeSeries::TimeSeries(const std::filesystem::path& file, std::size_t every)
    : file_(file), every_(every ? every : 1) {
  file_.stream() << "iteration,time [s],stage,T [K],L_x [m],L_y [m],L_z [m],"
                    "eps_xx [1],eps_yy [1],eps_zz [1],sigma_xx [Pa],sigma_yy [Pa],sigma_zz [Pa],"
                    "alpha_Mx [1/K],alpha_My [1/K],alpha_Mz [1/K],E_M [Pa],nu_M [1],"
                    "kinetic_energy [J],broken_bonds [1]\n";
}

void TimeSeries::begin_stage(const dem::Engine& engine, const std::string& stage) {
  stage_ = stage;
  L_start_ = dem::probe_box(engine).length;
  T_start_ = engine.temperature();
  write_row(engine, stage);
}

void TimeSeries::observe(const dem::Engine& engine, const char* stage) {
  if (engine.iteration() % every_ == 0) write_row(engine, stage);
}

void TimeSeries::write_row(const dem::Engine& engine, const std::string& stage) {
  probe_ = dem::probe_box(engine);
  strain_ = dem::strain_from(probe_, L_start_);
  std::ostream& o = file_.stream();
  const double dT = engine.temperature() - T_start_;
  o << engine.iteration() << ',' << engine.iteration() * engine.time_step() << ',' << stage << ','
    << engine.temperature() << ',' << probe_.length.x() << ',' << probe_.length.y() << ','
    << probe_.length.z() << ',' << strain_.x() << ',' << strain_.y() << ',' << strain_.z() << ','
    << probe_.stress.x() << ',' << probe_.stress.y() << ',' << probe_.stress.z() << ',';
  if (stage_ == "dilatometry" && dT != 0)
    o << strain_.x() / dT << ',' << strain_.y() / dT << ',' << strain_.z() / dT << ',';
  else
    o << ",,,";
  if (stage_ == "tensile" && strain_.x() != 0)
    o << probe_.stress.x() / strain_.x() << ',' << -0.5 * (strain_.y() + strain_.z()) / strain_.x() << ',';
  else
    o << ",,";
  o << engine.kinetic_energy() << ',' << engine.broken_bonds() << '\n';
}

}  // namespace thermodem
