// Helpers of the FMI tests: the built FMUs, loaded through the master library (unzip +
// dlopen), a small scenario, and runs of a cooling schedule recording every output.
#pragma once

#include "master/fmu.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fmi_test {

namespace fs = std::filesystem;
using fmi_master::Fmu;
using fmi_master::Instance;

inline const fs::path kFmu2 = THERMODEM_FMU2;
inline const fs::path kFmu3 = THERMODEM_FMU3;
inline const std::string kSmallScenario = THERMODEM_SOURCE_DIR "/tests/fmi/data/small.yaml";

inline std::uint32_t vr_of(const Fmu& f, const std::string& name) {
  const fmi_master::ModelVariable* v = f.model().find(name);
  REQUIRE(v != nullptr);
  return v->vr;
}

// Every output after a step, bit for bit comparable.
struct Outputs {
  double t = 0;
  std::vector<double> reals;        // sigma_xx..zz, eps_xx..zz, damage, T_sample, crack_area_density
  std::vector<std::int32_t> ints;   // broken_bonds, bonds, iterations
  bool operator==(const Outputs& o) const {
    if (reals.size() != o.reals.size() || ints != o.ints || std::memcmp(&t, &o.t, sizeof t) != 0) return false;
    return std::memcmp(reals.data(), o.reals.data(), reals.size() * sizeof(double)) == 0;
  }
};

inline Outputs read_outputs(Instance& in, double t) {
  const Fmu& f = in.fmu();
  Outputs o;
  o.t = t;
  for (const char* n :
       {"sigma_xx", "sigma_yy", "sigma_zz", "eps_xx", "eps_yy", "eps_zz", "damage", "T_sample", "crack_area_density"}) {
    double x = 0;
    REQUIRE(in.get_real(vr_of(f, n), x) == fmi_master::kOK);
    o.reals.push_back(x);
  }
  for (const char* n : {"broken_bonds", "bonds", "iterations"}) {
    std::int32_t x = 0;
    REQUIRE(in.get_integer(vr_of(f, n), x) == fmi_master::kOK);
    o.ints.push_back(x);
  }
  return o;
}

struct Settings {
  std::string scenario = kSmallScenario;
  std::int32_t seed = 0;
  double max_dT = 0.5;
  std::int32_t relax_max = 200;
  std::string relaxation = "every_step";
};

// Instantiates and sets the parameters (small scenario, fast stepper settings).
inline std::unique_ptr<Instance> instantiate(Fmu& f, const std::string& name, const Settings& s = {}) {
  auto in = f.instantiate(name);
  REQUIRE(in->set_string(vr_of(f, "scenario"), s.scenario) == fmi_master::kOK);
  REQUIRE(in->set_integer(vr_of(f, "seed"), s.seed) == fmi_master::kOK);
  REQUIRE(in->set_real(vr_of(f, "max_dT_per_iteration"), s.max_dT) == fmi_master::kOK);
  REQUIRE(in->set_string(vr_of(f, "relaxation"), s.relaxation) == fmi_master::kOK);
  REQUIRE(in->set_integer(vr_of(f, "relax_max_iterations"), s.relax_max) == fmi_master::kOK);
  REQUIRE(in->set_integer(vr_of(f, "threads"), 1) == fmi_master::kOK);
  return in;
}

inline std::unique_ptr<Instance> start(Fmu& f, const std::string& name, const Settings& s = {}) {
  auto in = instantiate(f, name, s);
  REQUIRE(in->enter_initialization(0.0, 430.0) == fmi_master::kOK);
  REQUIRE(in->exit_initialization() == fmi_master::kOK);
  return in;
}

// The cooling 723.15 K -> 293.15 K over 430 s, T at the end of each step (as a schedule
// stage of `thermodem run` computes it).
inline double cooling_T(double t) { return 723.15 + (293.15 - 723.15) * ((t - 0.0) / (430.0 - 0.0)); }
inline double next_time(double t, double h) {
  const double n = t + h;
  return n >= 430.0 - 1e-9 * h ? 430.0 : n;
}

// Steps from t until t_end (<= 430) with step h; returns the outputs after each step.
inline std::vector<Outputs> cool(Instance& in, double& t, double h, double t_end = 430.0) {
  std::vector<Outputs> out;
  const std::uint32_t T = vr_of(in.fmu(), "T");
  while (t < t_end - 1e-9 * h) {
    const double next = next_time(t, h);
    REQUIRE(in.set_real(T, cooling_T(next)) == fmi_master::kOK);
    const auto s = in.do_step(t, next - t);
    INFO(in.last_error());
    REQUIRE(s == fmi_master::kOK);
    t = next;
    out.push_back(read_outputs(in, t));
  }
  return out;
}

inline bool logged(const Instance& in, const std::string& fragment) {
  for (const auto& r : in.log())
    if (r.status >= fmi_master::kError && r.category == "logStatusError" && r.message.find(fragment) != std::string::npos)
      return true;
  return false;
}

}  // namespace fmi_test
