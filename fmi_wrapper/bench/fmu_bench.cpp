// Cost of the FMU's calls through dlopen (not a test): doStep of a given temperature change,
// and GetFMUstate + SerializeFMUstate (size and time).
// Usage: thermodem_fmu_bench FMU [--scenario FILE] [--dT K] [--steps N] [--threads T]
//                            [--measure-at N1,N2,...]
// --measure-at: no line per step; GetFMUstate and SerializeFMUstate (size, time) after each
// of these numbers of doSteps (e.g. --dT 0 --measure-at 100,10000,100000: the state's cost
// against the length of the co-simulation).
#include "master/fmu.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Options {
  std::string scenario;
  double dT = 1.0;
  int steps = 3, threads = 1;
  std::vector<long> measure_at;
};

// The options after the FMU; an unknown one ends the program with exit code 2.
Options parse_options(int argc, char** argv) {
  Options o;
  for (int k = 2; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--scenario") o.scenario = argv[k + 1];
    else if (a == "--dT") o.dT = std::atof(argv[k + 1]);
    else if (a == "--steps") o.steps = std::atoi(argv[k + 1]);
    else if (a == "--threads") o.threads = std::atoi(argv[k + 1]);
    else if (a == "--measure-at") {
      std::stringstream list(argv[k + 1]);
      for (std::string item; std::getline(list, item, ',');) o.measure_at.push_back(std::atol(item.c_str()));
    } else {
      std::fprintf(stderr, "thermodem_fmu_bench: unknown option %s\n", a.c_str());
      std::exit(2);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: thermodem_fmu_bench FMU [--scenario FILE] [--dT K] [--steps N] [--threads T]\n");
    return 2;
  }
  const Options o = parse_options(argc, argv);
  const std::string& scenario = o.scenario;
  double dT = o.dT;
  const int steps = o.steps, threads = o.threads;
  const std::vector<long>& measure_at = o.measure_at;
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  try {
    auto fmu = fmi_master::Fmu::open(argv[1]);
    auto in = fmu->instantiate("bench");
    auto vr = [&](const char* n) { return fmu->model().find(n)->vr; };
    auto ok = [&](int s, const char* what) {
      if (s >= fmi_master::kError) {
        std::fprintf(stderr, "%s failed: %s\n", what, in->last_error().c_str());
        std::exit(1);
      }
    };
    if (!scenario.empty()) ok(in->set_string(vr("scenario"), scenario), "scenario");
    ok(in->set_integer(vr("threads"), threads), "threads");
    const auto t0 = Clock::now();
    ok(in->enter_initialization(0, std::nullopt), "enter initialization");
    ok(in->exit_initialization(), "exit initialization (sample load and engine setup)");
    const auto t1 = Clock::now();
    std::int32_t bonds = 0, it0 = 0, it1 = 0;
    ok(in->get_integer(vr("bonds"), bonds), "bonds");
    double T = 0;
    ok(in->get_real(vr("T_sample"), T), "T");
    std::printf("initialization: %.3f s (%d bonds, T = %.2f K)\n", seconds(t0, t1), bonds, T);
    double t = 0;
    // GetFMUstate, then SerializeFMUstate into `bytes`; their times [s].
    auto get_and_serialize = [&](void*& s, std::vector<std::uint8_t>& bytes) {
      const auto a = Clock::now();
      ok(in->get_state(&s), "GetFMUstate");
      const auto b = Clock::now();
      ok(in->serialize_state(s, bytes), "SerializeFMUstate");
      return std::make_pair(seconds(a, b), seconds(b, Clock::now()));
    };
    if (!measure_at.empty()) {
      std::printf("%10s  %12s  %14s  %14s\n", "doSteps", "GetFMUstate s", "serialized B", "Serialize s");
      long done = 0;
      for (long n : measure_at) {
        for (; done < n; ++done) {
          T -= dT;
          ok(in->set_real(vr("T"), T), "T");
          ok(in->do_step(t, 1.0), "doStep");
          t += 1.0;
        }
        void* s = nullptr;
        std::vector<std::uint8_t> bytes;
        const auto [get_s, serialize_s] = get_and_serialize(s, bytes);
        std::printf("%10ld  %12.4f  %14zu  %14.4f\n", n, get_s, bytes.size(), serialize_s);
        std::fflush(stdout);
        in->free_state(&s);
      }
      ok(in->terminate(), "terminate");
      return 0;
    }
    for (int k = 0; k < steps; ++k) {
      T -= dT;
      ok(in->set_real(vr("T"), T), "T");
      ok(in->get_integer(vr("iterations"), it0), "iterations");
      const auto a = Clock::now();
      ok(in->do_step(t, 1.0), "doStep");
      const auto b = Clock::now();
      t += 1.0;
      ok(in->get_integer(vr("iterations"), it1), "iterations");
      std::printf("doStep %d of %.3g K: %.3f s, %d DEM iterations (%.3f ms per iteration)\n", k + 1, dT, seconds(a, b),
                  it1 - it0, 1e3 * seconds(a, b) / std::max(1, it1 - it0));
    }
    void* s = nullptr;
    std::vector<std::uint8_t> bytes;
    const auto [get_s, serialize_s] = get_and_serialize(s, bytes);
    const auto c = Clock::now();
    void* r = nullptr;
    ok(in->deserialize_state(bytes, &r), "DeSerializeFMUstate");
    ok(in->set_state(r), "SetFMUstate");
    const auto d = Clock::now();
    std::printf("GetFMUstate: %.3f s; SerializedFMUstateSize + SerializeFMUstate: %.3f s, %zu bytes (%.1f MB); "
                "DeSerialize + SetFMUstate: %.3f s\n",
                get_s, serialize_s, bytes.size(), bytes.size() / 1e6, seconds(c, d));
    in->free_state(&s);
    in->free_state(&r);
    ok(in->terminate(), "terminate");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "thermodem_fmu_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
