// What a cooling through the FMU costs and gives, against the direct run (a study, not a
// test). Drives the FMU through dlopen from 723.15 K to 293.15 K (450 -> 20 C) in
// master steps of --step-K (1 K per second of master time), with the given relaxation
// parameters, and the direct run of the same scenario in-process: a dilatometry ramp of
// -430 K at the same max_dT_per_iteration. For each: DEM iterations, wall time of the
// steps, broken bonds, and how far the outputs are from the fully relaxed ones (every
// --relaxed-every K: the state is copied and relaxed until sigma and eps change per
// iteration by less than 1 Pa and 1e-13, at most 20,000 iterations). At the end, as the
// bundled default run does (scenarios/default.yaml), 1,000 relaxation iterations and a frozen
// tensile test (2e-11 m per iteration to eps_xx = 1e-4) give E_M.
//
// Usage: thermodem_cosim_study FMU [--step-K K] [--relaxation none|hold|every_step]
//          [--sigma-tol PA] [--eps-tol E] [--relax-max N] [--relaxed-every K] [--threads T]
//          [--direct] [--trace]
//   --direct   also the direct run (and compare the FMU's final outputs with it, bit for bit)
//   --trace    print, for the first step after 573.15 K, the outputs' change per iteration
//              while the copy relaxes (to see what a tolerance means)
#include "fmu/snapshot.hpp"
#include "master/fmu.hpp"
#include "thermodem/core/master_time.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/stepper/stepper.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
// CPU time of the process [s]: on a shared machine a fairer measure of the work than the wall.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

constexpr double kT0 = 723.15, kT1 = 293.15;

struct Distance {
  double sigma_Pa = 0, eps = 0, eps_relative = 0;  // largest over the components and the points
  long broken = 0;                                 // largest extra breaks while relaxing
  void add(const dem::StepperOutputs& o, const dem::StepperOutputs& relaxed) {
    for (int a = 0; a < 3; ++a) {
      sigma_Pa = std::max(sigma_Pa, std::fabs(o.sigma_Pa[a] - relaxed.sigma_Pa[a]));
      const double d = std::fabs(o.eps[a] - relaxed.eps[a]);
      eps = std::max(eps, d);
      if (relaxed.eps[a] != 0) eps_relative = std::max(eps_relative, d / std::fabs(relaxed.eps[a]));
    }
    broken = std::max(broken, static_cast<long>(relaxed.broken_bonds) - static_cast<long>(o.broken_bonds));
  }
};

// The fully relaxed outputs of a stepper state: a copy iterated until, in 400 iterations in a
// row (a full period of the sample's slowest oscillation, about 400 iterations at 2,000
// elements), no sigma changed by more than 1 Pa and no eps by more than 1e-13 per iteration,
// at most 30,000 iterations.
dem::StepperOutputs fully_relaxed(const dem::EngineState& engine, const dem::StepperState& state, bool trace) {
  dem::Stepper s(dem::Engine(engine), state);
  dem::StepperOutputs before = s.outputs();
  int calm = 0;
  for (int k = 1; k <= 30000 && calm < 400; ++k) {
    s.engine().iterate();
    const dem::StepperOutputs now = s.outputs();
    double ds = 0, de = 0;
    for (int a = 0; a < 3; ++a) {
      ds = std::max(ds, std::fabs(now.sigma_Pa[a] - before.sigma_Pa[a]));
      de = std::max(de, std::fabs(now.eps[a] - before.eps[a]));
    }
    calm = ds <= 1.0 && de <= 1e-13 ? calm + 1 : 0;
    if (trace && (k <= 10 || k % 100 == 0))
      std::printf("  relaxing: iteration %4d  max |d sigma| %.3e Pa  max |d eps| %.3e  sigma_xx %.6e  eps_xx %.9e\n", k,
                  ds, de, now.sigma_Pa[0], now.eps[0]);
    before = now;
  }
  return s.outputs();
}

// E_M of a state: 1,000 relaxation iterations, then the frozen tensile test of the default.
double tensile_E_M(dem::Engine engine) {
  engine.iterate(1000);
  dem::TensileStage t;
  t.displacement_per_iteration_m = 2.0e-11;
  t.max_strain = 1.0e-4;
  t.frozen = true;
  return dem::run_tensile(engine, t).E_M_Pa;
}

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "thermodem_cosim_study: %s\n", what.c_str());
  std::exit(1);
}

struct Options {
  double step_K = 1, relaxed_every_K = 50;
  std::string relaxation;
  double sigma_tol = 0, eps_tol = 0;
  int relax_max = -1, threads = 1;
  bool direct = false, trace = false, dwell = false;
};

Options parse_options(int argc, char** argv) {
  Options o;
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) die(a + " needs a value");
      return argv[++k];
    };
    if (a == "--step-K") o.step_K = std::atof(value().c_str());
    else if (a == "--o.relaxation") o.relaxation = value();
    else if (a == "--sigma-tol") o.sigma_tol = std::atof(value().c_str());
    else if (a == "--eps-tol") o.eps_tol = std::atof(value().c_str());
    else if (a == "--relax-max") o.relax_max = std::atoi(value().c_str());
    else if (a == "--relaxed-every") o.relaxed_every_K = std::atof(value().c_str());
    else if (a == "--o.threads") o.threads = std::atoi(value().c_str());
    else if (a == "--o.direct") o.direct = true;
    else if (a == "--o.trace") o.trace = true;
    else if (a == "--o.dwell") o.dwell = true;
    else die("unknown option " + a);
  }
  if (!(o.step_K > 0) || !(o.relaxed_every_K > 0)) die("--step-K and --relaxed-every must be > 0");
  return o;
}

// The direct run of the FMU's scenario (from `folder`, the unzipped FMU): the dilatometry ramp
// at the FMU's max_dT_per_iteration `dT`, probed at the same temperatures, against the relaxed
// outputs, and its final outputs against the FMU's.
void direct_run(const std::filesystem::path& folder, const Options& o, double dT, const dem::StepperOutputs& fmu_out) {
  const int threads = o.threads;
  const double relaxed_every_K = o.relaxed_every_K;
  // The direct run of the same scenario: the dilatometry ramp, probed at the same temperatures.
  dem::Engine e =
      dem::engine_from_scenario(dem::read_scenario(folder / "resources" / "scenario.yaml"), threads).engine;
  dem::StepperSettings settings;
  settings.max_dT_per_iteration_K = dT;
  const dem::Stepper reference(dem::Engine(e.state()), settings);  // the strain reference lengths
  dem::DilatometryStage st;
  st.delta_T_K = kT1 - kT0;
  st.dT_per_iteration_K = dT;
  Distance dd;
  double probe = kT0 - relaxed_every_K;
  std::vector<dem::EngineState> probes;
  const auto a = Clock::now();
  const double c = cpu_seconds();
  dem::run_dilatometry(e, st, [&](const char*) {
    if (e.temperature() <= probe + 1e-9) {
      probes.push_back(e.state());
      probe -= relaxed_every_K;
    }
  });
  const double direct_wall = seconds_since(a), direct_cpu = cpu_seconds() - c;
  probes.push_back(e.state());  // and the end, as the FMU's
  for (const dem::EngineState& p : probes) {
    dem::StepperState s = reference.state();
    s.input_T_K = p.temperature_K;
    dem::Stepper here(dem::Engine(p), s);
    dd.add(here.outputs(), fully_relaxed(p, s, false));
  }
  dem::StepperState s = reference.state();
  s.input_T_K = e.temperature();
  const dem::StepperOutputs direct_out = dem::Stepper(dem::Engine(e.state()), s).outputs();
  const bool same = direct_out.iteration == fmu_out.iteration && direct_out.T_K == fmu_out.T_K &&
                    std::memcmp(direct_out.sigma_Pa, fmu_out.sigma_Pa, sizeof fmu_out.sigma_Pa) == 0 &&
                    std::memcmp(direct_out.eps, fmu_out.eps, sizeof fmu_out.eps) == 0 &&
                    direct_out.broken_bonds == fmu_out.broken_bonds;
  const auto iterations = static_cast<unsigned long long>(e.iteration());
  const std::size_t direct_broken = e.broken_bonds();
  const double direct_E_M = tensile_E_M(std::move(e));
  std::printf("direct ramp:          %llu iterations, %.2f s (CPU %.2f s), %zu broken bonds, E_M %.2f GPa; from the relaxed "
              "outputs: sigma %.3e Pa, eps %.3e (%.2e of it), %ld more broken; the FMU's final outputs %s\n",
              iterations, direct_wall, direct_cpu, direct_broken, direct_E_M / 1e9, dd.sigma_Pa, dd.eps, dd.eps_relative,
              dd.broken, same ? "are the same bits" : "differ");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: thermodem_cosim_study FMU [--step-K K] [--o.relaxation none|hold|every_step] [--sigma-tol PA] "
                 "[--eps-tol E] [--relax-max N] [--relaxed-every K] [--o.threads T] [--direct] [--o.trace]\n");
    return 2;
  }
  const Options o = parse_options(argc, argv);
  try {
    auto fmu = fmi_master::Fmu::open(argv[1]);
    auto in = fmu->instantiate("study");
    auto vr = [&](const char* n) { return fmu->model().find(n)->vr; };
    auto ok = [&](int s, const char* what) {
      if (s >= fmi_master::kError) die(std::string(what) + " failed: " + in->last_error());
    };
    ok(in->set_integer(vr("threads"), o.threads), "threads");
    if (!o.relaxation.empty()) ok(in->set_string(vr("relaxation"), o.relaxation), "relaxation");
    if (o.sigma_tol > 0) ok(in->set_real(vr("relax_sigma_tolerance"), o.sigma_tol), "relax_sigma_tolerance");
    if (o.eps_tol > 0) ok(in->set_real(vr("relax_eps_tolerance"), o.eps_tol), "relax_eps_tolerance");
    if (o.relax_max >= 0) ok(in->set_integer(vr("relax_max_iterations"), o.relax_max), "relax_max_iterations");
    const double t_end = kT0 - kT1;  // 1 K per second
    ok(in->enter_initialization(0, t_end), "enter initialization");
    ok(in->exit_initialization(), "exit initialization");
    std::string mode;
    ok(in->get_string(vr("relaxation"), mode), "relaxation");
    double dT = 0;
    ok(in->get_real(vr("max_dT_per_iteration"), dT), "max_dT_per_iteration");
    auto snapshot = [&] {
      void* s = nullptr;
      ok(in->get_state(&s), "GetFMUstate");
      std::vector<std::uint8_t> bytes;
      ok(in->serialize_state(s, bytes), "SerializeFMUstate");
      ok(in->free_state(&s), "FreeFMUstate");
      return thermodem::fmu::deserialize_snapshot(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
    };

    Distance d;
    double wall = 0, cpu = 0, next_probe = kT0 - o.relaxed_every_K;
    bool traced = false;
    std::int32_t it0 = 0;
    ok(in->get_integer(vr("iterations"), it0), "iterations");
    for (double t = 0; t < t_end;) {
      const double next = dem::next_master_time(t, o.step_K, t_end);
      ok(in->set_real(vr("T"), kT0 + (kT1 - kT0) * (next / t_end)), "T");
      const auto a = Clock::now();
      const double c = cpu_seconds();
      ok(in->do_step(t, next - t), "doStep");
      wall += seconds_since(a);
      cpu += cpu_seconds() - c;
      t = next;
      const double T = kT0 - t;
      if (T <= next_probe + 1e-9 || t == t_end) {
        const thermodem::fmu::Snapshot s = snapshot();
        const bool do_trace = o.trace && !traced && T <= 573.15 + 1e-9;
        traced = traced || do_trace;
        const dem::StepperOutputs relaxed = fully_relaxed(s.checkpoint->engine, s.checkpoint->stepper, do_trace);
        dem::Stepper here(dem::Engine(s.checkpoint->engine), s.checkpoint->stepper);
        d.add(here.outputs(), relaxed);
        next_probe -= o.relaxed_every_K;
      }
    }
    std::int32_t it1 = 0, broken = 0;
    ok(in->get_integer(vr("iterations"), it1), "iterations");
    ok(in->get_integer(vr("broken_bonds"), broken), "broken_bonds");
    const thermodem::fmu::Snapshot last = snapshot();
    const dem::StepperOutputs fmu_out = dem::Stepper(dem::Engine(last.checkpoint->engine), last.checkpoint->stepper).outputs();
    const double E_M = tensile_E_M(dem::Engine(last.checkpoint->engine, o.threads));
    std::printf("FMU  %-10s steps of %g K: %d iterations (%.3f x the ramp's %.0f), doStep %.2f s (CPU %.2f s), %d broken bonds, "
                "E_M %.2f GPa; from the relaxed outputs: sigma %.3e Pa, eps %.3e (%.2e of it), %ld more broken\n",
                mode.c_str(), o.step_K, it1 - it0, (it1 - it0) / std::ceil((kT0 - kT1) / dT - 1e-9),
                std::ceil((kT0 - kT1) / dT - 1e-9), wall, cpu, broken, E_M / 1e9, d.sigma_Pa, d.eps, d.eps_relative,
                d.broken);
    if (o.dwell) {  // one more step at the same input: a hold
      ok(in->do_step(t_end, 1.0), "doStep (o.dwell)");
      std::int32_t it2 = 0;
      ok(in->get_integer(vr("iterations"), it2), "iterations");
      const thermodem::fmu::Snapshot s = snapshot();
      Distance dh;
      dem::Stepper here(dem::Engine(s.checkpoint->engine), s.checkpoint->stepper);
      dh.add(here.outputs(), fully_relaxed(s.checkpoint->engine, s.checkpoint->stepper, false));
      std::printf("dwell at %.2f K: %d iterations; from the relaxed outputs: sigma %.3e Pa, eps %.3e (%.2e of it), "
                  "%ld more broken\n",
                  kT1, it2 - it1, dh.sigma_Pa, dh.eps, dh.eps_relative, dh.broken);
    }
    ok(in->terminate(), "terminate");

    if (o.direct) direct_run(fmu->folder(), o, dT, fmu_out);
  } catch (const std::exception& e) {
    die(e.what());
  }
  return 0;
}
