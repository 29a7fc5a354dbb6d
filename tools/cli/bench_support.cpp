#include "cli/bench_support.hpp"

#include "driver/run.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <chrono>
#include <cmath>

namespace thermodem {

std::uint64_t state_hash(const dem::ElementStore& el) {
  std::uint64_t h = dem::kFnvOffset;
  auto mix = [&h](const std::vector<double>& v) { h = dem::fnv1a(v.data(), v.size() * sizeof(double), h); };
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

dem::Material bench_glass() {
  dem::Material m;
  m.name = "glass";
  m.E_mu_Pa = 5.2e12;
  m.R_mu = 0.1;
  m.alpha_mu_per_K = 11.6e-6;
  m.density_kg_per_m3 = 2570;
  m.sigma_f_mu_Pa = 60e6;
  return m;
}

std::unique_ptr<dem::Engine> bench_engine_for(const dem::SampleGeometry& g, int threads, bool breaking, bool pinned) {
  dem::EngineSettings s;
  s.threads = threads;
  auto engine = std::make_unique<dem::Engine>(g, std::vector<dem::Material>{bench_glass()}, s);
  if (pinned && threads > 0) engine->pin_threads(threads);
  engine->set_breaking(breaking);
  engine->set_temperature(s.reference_temperature_K + 10.0);
  return engine;
}

BenchSample bench_sample(std::size_t elements, const std::string& sample_dir) {
  dem::Scenario sc;
  dem::PackingSpec spec;
  spec.elements = elements;
  spec.box_side_m = 2.2e-3 * std::cbrt(static_cast<double>(elements) / 10000.0);  // same element size
  sc.sample.build = spec;
  std::filesystem::path cached;
  if (!sample_dir.empty()) {
    cached = std::filesystem::path(sample_dir) / ("bench_" + std::to_string(elements) + ".h5");
    if (std::filesystem::exists(cached)) {
      sc.sample.build.reset();
      sc.sample.load = cached;
    }
  }
  BenchSample out;
  const auto t0 = std::chrono::steady_clock::now();
  out.geometry = obtain_sample(sc, out.stats);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.loaded = sc.sample.load.has_value();
  if (!cached.empty() && !out.loaded) {
    std::filesystem::create_directories(cached.parent_path());
    dem::write_sample(out.geometry, cached);
  }
  return out;
}

}  // namespace thermodem
