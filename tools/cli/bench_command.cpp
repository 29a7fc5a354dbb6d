// `thermodem bench`: packing time, iterations and bond-updates per second, thread determinism.
#include "cli/commands.hpp"
#include "cli/run.hpp"
#include "engine/engine.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sys/resource.h>

namespace thermodem {
namespace {

using Clock = std::chrono::steady_clock;

// FNV-1a hash of the evolving element state, to compare runs bit for bit.
std::uint64_t state_hash(const dem::ElementStore& el) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const std::vector<double>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < v.size() * sizeof(double); ++k) h = (h ^ p[k]) * 1099511628211ull;
  };
  for (const auto* a : {&el.position, &el.velocity, &el.angular_velocity, &el.force, &el.torque}) {
    mix(a->x);
    mix(a->y);
    mix(a->z);
  }
  mix(el.orientation.w);
  mix(el.orientation.x);
  mix(el.orientation.y);
  mix(el.orientation.z);
  return h;
}

dem::Material bench_glass() {  // paper Table 3
  dem::Material m;
  m.name = "glass";
  m.E_mu_Pa = 5.2e12;
  m.R_mu = 0.1;
  m.alpha_mu_per_K = 11.6e-6;
  m.density_kg_per_m3 = 2570;
  return m;
}

struct BenchResult {
  double iterations_per_s = 0;
  std::uint64_t hash = 0;
};

// Warm-up, then `repeats` timed blocks of `iterations`; median rate. The sample is heated
// by 10 K at the start so that every bond carries load.
BenchResult bench_engine(const dem::SampleGeometry& g, int threads, std::size_t iterations, int repeats) {
  dem::EngineSettings s;
  s.threads = threads;
  dem::Engine engine(g, {bench_glass()}, s);
  engine.set_temperature(s.reference_temperature_K + 10.0);
  engine.iterate(std::max<std::size_t>(iterations / 5, 10));
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    engine.iterate(iterations);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    rates.push_back(static_cast<double>(iterations) / dt);
  }
  std::sort(rates.begin(), rates.end());
  return {rates[rates.size() / 2], state_hash(engine.elements())};
}

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("bench", "print performance figures (packing, iterations/s, bond-updates/s)");
  auto sizes = std::make_shared<std::vector<std::size_t>>(std::vector<std::size_t>{2000, 10000});
  auto threads = std::make_shared<std::vector<int>>(std::vector<int>{1, 2});
  auto iterations = std::make_shared<std::size_t>(500);
  auto repeats = std::make_shared<int>(5);
  auto json_out = std::make_shared<bool>(false);
  cmd->add_option("--elements", *sizes, "sample sizes")->capture_default_str();
  cmd->add_option("--threads", *threads, "thread counts")->capture_default_str();
  cmd->add_option("--iterations", *iterations, "iterations per timed block")->capture_default_str();
  cmd->add_option("--repeats", *repeats, "timed blocks (median quoted)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--json", *json_out, "one JSON object per line");
  cmd->callback([&exit_code, sizes, threads, iterations, repeats, json_out] {
    exit_code = guarded([&] {
      for (std::size_t n : *sizes) {
        dem::Scenario sc;
        dem::PackingSpec spec;
        spec.elements = n;
        spec.box_side_m = 2.2e-3 * std::cbrt(static_cast<double>(n) / 10000.0);  // same element size
        sc.sample.build = spec;
        dem::SampleStats stats;
        const dem::SampleGeometry g = obtain_sample(sc, stats);
        if (!*json_out)
          std::printf("elements %zu: bonds %zu, packing %.3f s\n", stats.elements, stats.bonds, stats.packing_seconds);
        std::uint64_t first_hash = 0;
        bool identical = true;
        for (int t : *threads) {
          const BenchResult r = bench_engine(g, t, *iterations, *repeats);
          if (t == threads->front()) first_hash = r.hash;
          identical = identical && r.hash == first_hash;
          const double bups = r.iterations_per_s * static_cast<double>(stats.bonds);
          const double eips = r.iterations_per_s * static_cast<double>(stats.elements);
          if (*json_out) {
            nlohmann::json j = {{"elements", stats.elements}, {"bonds", stats.bonds}, {"threads", t},
                                {"iterations", *iterations * *repeats}, {"iterations_per_s", r.iterations_per_s},
                                {"bond_updates_per_s", bups}, {"element_iterations_per_s", eips},
                                {"packing_s", stats.packing_seconds}, {"peak_rss_bytes", peak_rss_bytes()},
                                {"state_hash", r.hash}};
            std::cout << j.dump() << "\n";
          } else {
            std::printf("  threads %d: %.1f iterations/s, %.3e bond-updates/s, %.3e element-iterations/s, state hash %016llx\n",
                        t, r.iterations_per_s, bups, eips, static_cast<unsigned long long>(r.hash));
          }
        }
        if (!*json_out && threads->size() > 1)
          std::printf("  final state bit-identical across thread counts: %s\n", identical ? "yes" : "NO");
        if (!identical) throw std::runtime_error("thread counts gave different states");
      }
      if (!*json_out) std::printf("peak RSS %.1f MiB\n", peak_rss_bytes() / 1048576.0);
    });
  });
}

}  // namespace thermodem
