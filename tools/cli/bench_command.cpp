// `thermodem bench`: packing time, iterations and bond-updates per second, thread determinism.
#include "cli/commands.hpp"

#include "cli/bench_support.hpp"
#include "driver/run.hpp"
#include "thermodem/analysis/fabric.hpp"
#include "thermodem/analysis/voronoi_cells.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <iostream>
#include <memory>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <sys/resource.h>
#include <unistd.h>

namespace thermodem {
namespace {

using Clock = std::chrono::steady_clock;

struct BenchResult {
  double iterations_per_s = 0;
  std::uint64_t hash = 0;
  std::size_t broken = 0;
};

long peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss * 1024L;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Warm-up, then `repeats` timed blocks of `iterations`; median rate. `engine_bytes` gets the
// bytes of the engine's arrays.
BenchResult bench_engine(const dem::SampleGeometry& g, int threads, bool breaking, std::size_t iterations,
                         int repeats, long* engine_bytes = nullptr) {
  const std::unique_ptr<dem::Engine> owned = bench_engine_for(g, threads, breaking, true);
  dem::Engine& engine = *owned;
  engine.iterate(std::max<std::size_t>(iterations / 5, 10));
  if (engine_bytes) *engine_bytes = static_cast<long>(engine.memory_bytes());
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    engine.iterate(iterations);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    rates.push_back(static_cast<double>(iterations) / dt);
  }
  return {median(rates), state_hash(engine.elements()), engine.broken_bonds()};
}

// Wall and CPU time (the process's, all threads) [s] of the bonds' facet areas and the box
// faces' shares (the Voronoi cells clipped to the box, voronoi_measures()) on `threads`: the part
// of an engine's construction, or restore, that the crack surface and the conduction's faces cost. The CPU time is the figure on a machine whose cores are shared.
struct FacetTime {
  double wall_s = 0, cpu_s = 0;
};
FacetTime facet_seconds(const dem::SampleGeometry& g, int threads) {
  dem::Vec3Array x;
  x.resize(g.size());
  for (std::size_t e = 0; e < g.size(); ++e) x.set(e, g.position[e]);
  dem::BondState b;
  for (const dem::BondPair& p : g.bonds) {
    b.i.push_back(p.i);
    b.j.push_back(p.j);
  }
  const dem::Adjacency adj = dem::Adjacency::build(g.size(), b.i, b.j);
  dem::ThreadTeam team;
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  const std::vector<double> area = dem::voronoi_measures(x, g.box_min, g.box_max, b, adj, team, threads).facet_area;
  const FacetTime t{std::chrono::duration<double>(Clock::now() - t0).count(),
                    static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC};
  if (area.size() != g.bonds.size()) throw std::logic_error("bench: facet areas of the wrong size");
  return t;
}

struct CheckpointSpeed {
  std::size_t hdf5_bytes = 0, buffer_bytes = 0;
  double write_s = 0, read_s = 0, serialize_s = 0, deserialize_s = 0;  // medians
};

// Full-state checkpoint of the sample's engine: HDF5 file (write includes the fsync) and
// Boost.Serialization buffer, `repeats` times each.
CheckpointSpeed bench_checkpoint(const dem::SampleGeometry& g, int repeats, const std::filesystem::path& dir) {
  dem::Engine engine(g, {bench_glass()}, dem::EngineSettings{});
  engine.iterate(10);
  const dem::Checkpoint c = dem::make_checkpoint(engine, dem::StepperState{});
  const std::filesystem::path file = dir / ("thermodem-bench-" + std::to_string(::getpid()) + ".h5");
  std::vector<double> w, r, se, de;
  CheckpointSpeed out;
  for (int k = 0; k < repeats; ++k) {
    auto t0 = Clock::now();
    dem::write_checkpoint(c, file);
    w.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    const dem::Checkpoint back = dem::read_checkpoint(file);
    r.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    const std::vector<std::byte> buffer = dem::serialize_checkpoint(c);
    se.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    const dem::Checkpoint restored = dem::deserialize_checkpoint(buffer.data(), buffer.size());
    de.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    out.buffer_bytes = buffer.size();
  }
  out.hdf5_bytes = std::filesystem::file_size(file);
  std::filesystem::remove(file);
  out.write_s = median(w);
  out.read_s = median(r);
  out.serialize_s = median(se);
  out.deserialize_s = median(de);
  return out;
}

// Cost of a checkpoint and of an in-memory state against the length of the run: a Stepper on
// the sample (the bench glass, breaking off) advanced by master steps of 1 s at a constant
// temperature (no ramp, so an advance costs its record and its probes, hardly an iteration),
// and at each count of `at`: the checkpoint as `thermodem run` assembles and writes it (engine
// and stepper state; HDF5 file, fsync included) and the state buffer an FMU state serializes
// (serialize_checkpoint), median of `repeats` each.
void bench_state_cost(const dem::SampleGeometry& g, const std::vector<std::uint64_t>& at, int repeats,
                      const std::filesystem::path& dir, bool json) {
  dem::EngineSettings s;
  s.threads = 1;
  dem::Engine engine(g, {bench_glass()}, s);
  engine.set_breaking(false);
  dem::Stepper stepper(std::move(engine), dem::StepperSettings{});
  const std::filesystem::path file = dir / ("thermodem-bench-state-" + std::to_string(::getpid()) + ".h5");
  if (!json) {
    std::printf("state cost against advances (%zu elements; medians of %d):\n", g.size(), repeats);
    std::printf("  %10s  %14s  %12s  %14s  %13s\n", "advances", "checkpoint B", "write s", "state buffer B",
                "serialize s");
  }
  std::uint64_t done = 0;
  for (std::uint64_t n : at) {
    const auto t_adv = Clock::now();
    for (; done < n; ++done) stepper.advance(1.0);
    const double adv_s = std::chrono::duration<double>(Clock::now() - t_adv).count();
    std::vector<double> w, se;
    std::size_t buffer_bytes = 0;
    for (int k = 0; k < repeats; ++k) {
      auto t0 = Clock::now();
      dem::write_checkpoint(dem::make_checkpoint(stepper.engine(), stepper.state()), file);  // as a run writes it
      w.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      t0 = Clock::now();
      // as an FMU state snapshot takes it
      buffer_bytes = dem::serialize_checkpoint(dem::make_checkpoint(stepper.engine(), stepper.state())).size();
      se.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    const auto file_bytes = static_cast<unsigned long long>(std::filesystem::file_size(file));
    if (json)
      std::cout << nlohmann::json{{"elements", g.size()},         {"advances", n},
                                  {"checkpoint_bytes", file_bytes}, {"checkpoint_write_s", median(w)},
                                  {"state_buffer_bytes", buffer_bytes}, {"serialize_s", median(se)}}
                       .dump()
                << std::endl;
    else
      std::printf("  %10llu  %14llu  %12.4f  %14zu  %13.4f   (advances took %.2f s)\n",
                  static_cast<unsigned long long>(n), file_bytes, median(w), buffer_bytes, median(se), adv_s);
    std::fflush(stdout);
  }
  std::filesystem::remove(file);
}

// Per-element cost across sample sizes, measured on all the sizes in turn: one engine per size
// (bench_engine_for, breaking), then `rounds` rounds that each run every
// size for about kScalingWork element-iterations (one second or so). The machine's speed drifts
// between minutes (up to 1.5x on this VM), and back-to-back blocks see the same speed, so the
// ratio within a round is the figure to trust; its median over rounds is quoted. Ratios are to
// the smallest size (`samples` is sorted by size). All the engines are held at once.
constexpr double kScalingWork = 3e6;  // element-iterations per size and round

struct ScalingResult {
  std::vector<double> ns_per_element_iteration;  // median over rounds, per size
  std::vector<double> ratio;                     // median over rounds of (cost / smallest size's cost)
  std::vector<double> ratio_min, ratio_max;
  // The parts of the iteration (Engine's IterationPhases), ns per element-iteration, median over
  // rounds, per size: predict, forces, failure check, correct.
  std::array<std::vector<double>, 4> phase_ns;
};
constexpr std::array<const char*, 4> kPhaseNames = {"predict", "forces", "failure_check", "correct"};
constexpr std::array<double dem::IterationPhases::*, 4> kPhaseParts = {
    &dem::IterationPhases::predict_s, &dem::IterationPhases::forces_s, &dem::IterationPhases::failure_s,
    &dem::IterationPhases::correct_s};

ScalingResult bench_scaling(const std::vector<dem::SampleGeometry>& samples, int threads, int rounds) {
  std::vector<std::unique_ptr<dem::Engine>> engines;
  std::vector<std::size_t> block;
  for (const dem::SampleGeometry& g : samples) {
    engines.push_back(bench_engine_for(g, threads, true, true));
    const double n = static_cast<double>(g.size());
    block.push_back(static_cast<std::size_t>(std::max(3.0, std::round(kScalingWork / n))));
    engines.back()->iterate(block.back());  // warm-up
  }
  const std::size_t k = samples.size();
  std::vector<std::vector<double>> ns(k), ratio(k);
  std::vector<std::array<std::vector<double>, 4>> phase_ns(k);
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> round(k);
    for (std::size_t m = 0; m < k; ++m) {
      dem::IterationPhases phases;
      engines[m]->set_phase_timer(&phases);
      const auto t0 = Clock::now();
      engines[m]->iterate(block[m]);
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
      engines[m]->set_phase_timer(nullptr);
      const double per = 1e9 / (static_cast<double>(block[m]) * static_cast<double>(samples[m].size()));
      round[m] = dt * per;
      ns[m].push_back(round[m]);
      for (std::size_t p = 0; p < kPhaseParts.size(); ++p) phase_ns[m][p].push_back(phases.*kPhaseParts[p] * per);
    }
    for (std::size_t m = 0; m < k; ++m) ratio[m].push_back(round[m] / round[0]);
  }
  ScalingResult out;
  for (std::size_t m = 0; m < k; ++m) {
    for (std::size_t p = 0; p < kPhaseParts.size(); ++p) out.phase_ns[p].push_back(median(phase_ns[m][p]));
    out.ns_per_element_iteration.push_back(median(ns[m]));
    out.ratio.push_back(median(ratio[m]));
    out.ratio_min.push_back(*std::min_element(ratio[m].begin(), ratio[m].end()));
    out.ratio_max.push_back(*std::max_element(ratio[m].begin(), ratio[m].end()));
  }
  return out;
}

// The options of `thermodem bench`.
struct BenchOptions {
  std::vector<std::size_t> sizes{2000, 10000};
  std::vector<int> threads{1, 2};
  std::size_t iterations = 500;
  int repeats = 5;
  bool json = false;
  bool no_checkpoint = false;
  std::string sample_dir;
  int scaling_rounds = 0;
  std::vector<std::uint64_t> state_cost;
};

void print_sample(const BenchSample& sample, const dem::SampleFabric& fabric) {
  const dem::SampleStats& stats = sample.stats;
  std::printf("elements %zu: bonds %zu, coordination %.3f, %s\n", stats.elements, stats.bonds, stats.coordination,
              sample.loaded ? ("sample loaded in " + std::to_string(sample.seconds) + " s").c_str()
                             : ("packing " + std::to_string(stats.packing_seconds) + " s, sample built in " +
                                std::to_string(sample.seconds) + " s").c_str());
  std::printf("  fabric eigenvalues %.5f %.5f %.5f, spread %.2e, |F - I/3| %.2e; interior (%zu elements "
              "> %.1f um from the faces, coordination %.3f, solid fraction %.4f; %zu bonds): %.5f %.5f %.5f, "
              "spread %.2e, |F - I/3| %.2e\n",
              fabric.all.eigenvalues[0], fabric.all.eigenvalues[1], fabric.all.eigenvalues[2],
              fabric.all.eigenvalue_spread, fabric.all.deviatoric_norm, fabric.interior_elements,
              fabric.margin_m * 1e6, fabric.interior_coordination, fabric.interior_solid_fraction,
              fabric.interior.bonds, fabric.interior.eigenvalues[0], fabric.interior.eigenvalues[1],
              fabric.interior.eigenvalues[2], fabric.interior.eigenvalue_spread,
              fabric.interior.deviatoric_norm);
  std::fflush(stdout);
}

// One sample on one thread count: breaking and frozen, memory, state hash, facet areas.
void report_threads(const BenchOptions& o, const BenchSample& sample, const dem::SampleFabric& fabric, int t,
                    const BenchResult& br, const BenchResult& fr, long engine_bytes) {
  const dem::SampleStats& stats = sample.stats;
  const double nb = static_cast<double>(stats.bonds), ne = static_cast<double>(stats.elements);
  const FacetTime facets = facet_seconds(sample.geometry, t);
  if (o.json) {
    nlohmann::json j = {{"elements", stats.elements},
                        {"bonds", stats.bonds},
                        {"threads", t},
                        {"iterations", o.iterations * static_cast<std::size_t>(o.repeats)},
                        {"iterations_per_s", br.iterations_per_s},
                        {"bond_updates_per_s", br.iterations_per_s * nb},
                        {"element_iterations_per_s", br.iterations_per_s * ne},
                        {"frozen_bond_updates_per_s", fr.iterations_per_s * nb},
                        {"frozen_element_iterations_per_s", fr.iterations_per_s * ne},
                        {"packing_s", stats.packing_seconds},
                        {"sample_s", sample.seconds},
                        {"sample_loaded", sample.loaded},
                        {"engine_bytes_per_element", static_cast<double>(engine_bytes) / ne},
                        {"peak_rss_bytes", peak_rss_bytes()},
                        {"state_hash", br.hash},
                        {"facet_areas_s", facets.wall_s},
                        {"facet_areas_cpu_s", facets.cpu_s},
                        {"bond_loop_isa", dem::isa_name(dem::chosen_isa())},
                        {"coordination", stats.coordination}};
    j.update(fabric_json(fabric));
    std::cout << j.dump() << std::endl;
    return;
  }
  std::printf("  threads %d, breaking: %.1f iterations/s, %.3e bond-updates/s, %.3e element-iterations/s\n", t,
              br.iterations_per_s, br.iterations_per_s * nb, br.iterations_per_s * ne);
  std::printf("  threads %d, frozen:   %.1f iterations/s, %.3e bond-updates/s, %.3e element-iterations/s\n", t,
              fr.iterations_per_s, fr.iterations_per_s * nb, fr.iterations_per_s * ne);
  std::printf("  threads %d: engine memory %.0f bytes per element (%.1f MiB), state hash %016llx\n", t,
              static_cast<double>(engine_bytes) / ne, engine_bytes / 1048576.0,
              static_cast<unsigned long long>(br.hash));
  std::printf("  threads %d: facet areas (Voronoi cells clipped to the box, once per engine) %.3f s "
              "(CPU %.3f s)\n", t, facets.wall_s, facets.cpu_s);
  std::fflush(stdout);
}

void print_checkpoint_speed(const dem::SampleGeometry& g, int repeats) {
  const CheckpointSpeed c = bench_checkpoint(g, std::min(repeats, 5), std::filesystem::temp_directory_path());
  const double mb = 1e-6;
  std::printf("  checkpoint HDF5 %.2f MB: write %.1f MB/s (%.3f s, fsync included), read %.1f MB/s (%.3f s)\n",
              c.hdf5_bytes * mb, c.hdf5_bytes * mb / c.write_s, c.write_s, c.hdf5_bytes * mb / c.read_s,
              c.read_s);
  std::printf("  checkpoint buffer %.2f MB: serialize %.1f MB/s (%.3f s), deserialize %.1f MB/s (%.3f s)\n",
              c.buffer_bytes * mb, c.buffer_bytes * mb / c.serialize_s, c.serialize_s,
              c.buffer_bytes * mb / c.deserialize_s, c.deserialize_s);
}

// One sample: its network, every thread count (whose final states must be the same bits), the
// checkpoint throughput.
void bench_size(const BenchOptions& o, const BenchSample& sample) {
  const dem::SampleFabric fabric = dem::sample_fabric(sample.geometry);  // isotropy of the bond network
  if (!o.json) print_sample(sample, fabric);
  std::uint64_t first_hash[2] = {0, 0};
  bool identical = true;
  for (int t : o.threads) {
    long engine_bytes = 0;
    const BenchResult br = bench_engine(sample.geometry, t, true, o.iterations, o.repeats, &engine_bytes);
    const BenchResult fr = bench_engine(sample.geometry, t, false, o.iterations, o.repeats);
    if (t == o.threads.front()) first_hash[0] = br.hash, first_hash[1] = fr.hash;
    identical = identical && br.hash == first_hash[0] && fr.hash == first_hash[1];
    report_threads(o, sample, fabric, t, br, fr, engine_bytes);
  }
  if (!o.json && o.threads.size() > 1)
    std::printf("  final states bit-identical across thread counts: %s\n", identical ? "yes" : "NO");
  if (!identical) throw std::runtime_error("thread counts gave different states");
  if (!o.no_checkpoint && !o.json) print_checkpoint_speed(sample.geometry, o.repeats);
}

// --scaling: the per-element cost of each size relative to the smallest, per thread count.
void report_scaling(const BenchOptions& o, std::vector<dem::SampleGeometry> kept) {
  std::sort(kept.begin(), kept.end(), [](const dem::SampleGeometry& a, const dem::SampleGeometry& b) {
    return a.size() < b.size();
  });
  for (int t : o.threads) {
    const ScalingResult sr = bench_scaling(kept, t, o.scaling_rounds);
    const double spread = *std::max_element(sr.ratio.begin(), sr.ratio.end()) /
                          *std::min_element(sr.ratio.begin(), sr.ratio.end());
    if (o.json) {
      std::vector<std::size_t> elements;
      for (const auto& g : kept) elements.push_back(g.size());
      nlohmann::json j = {{"scaling_rounds", o.scaling_rounds},
                          {"threads", t},
                          {"elements", elements},
                          {"ns_per_element_iteration", sr.ns_per_element_iteration},
                          {"cost_ratio_to_smallest", sr.ratio},
                          {"cost_ratio_min", sr.ratio_min},
                          {"cost_ratio_max", sr.ratio_max},
                          {"cost_spread", spread}};
      for (std::size_t p = 0; p < kPhaseNames.size(); ++p)
        j["phase_ns_per_element_iteration"][kPhaseNames[p]] = sr.phase_ns[p];
      std::cout << j.dump() << std::endl;
      continue;
    }
    std::printf("scaling, threads %d, %d rounds over the sizes in turn (breaking):\n", t, o.scaling_rounds);
    for (std::size_t m = 0; m < kept.size(); ++m)
      std::printf("  elements %zu: %.1f ns per element-iteration, cost relative to %zu elements %.3f "
                  "(rounds %.3f to %.3f)\n",
                  kept[m].size(), sr.ns_per_element_iteration[m], kept[0].size(),
                  sr.ratio[m], sr.ratio_min[m], sr.ratio_max[m]);
    for (std::size_t m = 0; m < kept.size(); ++m)
      std::printf("  elements %zu, ns per element-iteration by part: predict %.1f, forces (bonds and "
                  "gather) %.1f, failure check %.1f, correct %.1f\n",
                  kept[m].size(), sr.phase_ns[0][m], sr.phase_ns[1][m], sr.phase_ns[2][m], sr.phase_ns[3][m]);
    std::printf("  per-element cost spread across sizes: %.3f (largest over smallest of these ratios)\n", spread);
    std::fflush(stdout);
  }
}

void run_bench(const BenchOptions& o) {
  if (!o.state_cost.empty()) {
    std::vector<std::uint64_t> at = o.state_cost;
    std::sort(at.begin(), at.end());
    bench_state_cost(bench_sample(o.sizes.front(), "").geometry, at, std::min(o.repeats, 3),
                     std::filesystem::temp_directory_path(), o.json);
    return;
  }
  std::vector<dem::SampleGeometry> kept;  // for --scaling
  if (!o.json)
    std::printf("bond loop compiled for %s%s\n", dem::isa_name(dem::chosen_isa()),
                dem::chosen_isa() == dem::widest_isa() ? "" : " (THERMODEM_ISA; not the widest)");
  for (std::size_t n : o.sizes) {
    const BenchSample sample = bench_sample(n, o.sample_dir);
    if (o.scaling_rounds > 0) kept.push_back(sample.geometry);
    bench_size(o, sample);
  }
  if (!o.json) std::printf("peak RSS %.1f MiB\n", peak_rss_bytes() / 1048576.0);
  if (o.scaling_rounds > 0 && kept.size() < 2)
    std::fprintf(stderr, "bench: --scaling needs two sizes or more in --elements; skipped\n");
  if (o.scaling_rounds > 0 && kept.size() > 1) report_scaling(o, std::move(kept));
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "bench", "performance figures: packing, iterations/s and bond-updates/s (breaking and frozen), checkpoint "
               "throughput, memory per element, thread determinism");
  auto o = std::make_shared<BenchOptions>();
  cmd->add_option("--elements", o->sizes, "sample sizes (glass cubes of the 10,000-in-2.2-mm element size)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "thread counts, each exactly (0: as many as measure fastest, up to all "
                                          "the CPUs)")
      ->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "iterations per timed block")->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "timed blocks after a warm-up (median quoted)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--samples", o->sample_dir,
                  "folder of reusable sample files bench_<N>.h5: loaded when present, written when not");
  cmd->add_flag("--no-checkpoint", o->no_checkpoint, "skip the checkpoint throughput figures");
  cmd->add_option("--scaling", o->scaling_rounds,
                  "then this many rounds over all sizes in turn, each thread count: per-element cost of each size "
                  "relative to the smallest, measured back to back (0: skip)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--state-cost", o->state_cost,
                  "only this: checkpoint and state-buffer size and time after each of these numbers of advances "
                  "of a Stepper on the first --elements size (e.g. --state-cost 100,10000,100000)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", o->json, "one JSON object per size and thread count");
  cmd->callback([&exit_code, o] { exit_code = guarded([&] { run_bench(*o); }); });
}

}  // namespace thermodem
