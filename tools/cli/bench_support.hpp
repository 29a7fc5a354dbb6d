// What `thermodem bench` and `thermodem bench-threads` share: the bench sample and engine, and
// the hash that compares their final states bit for bit.
#pragma once

#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/core/sample_geometry.hpp"
#include "thermodem/engine/engine.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace thermodem {

// FNV-1a hash of the evolving element state, to compare runs bit for bit.
std::uint64_t state_hash(const dem::ElementStore& el);

// Paper Table 3's glass. Its finite strength makes the failure check run on every element in
// the "breaking" runs (with sigma_f_mu = inf, the default, the engine skips the check). The
// 10 K heating of a free single-phase cube loads every bond but breaks none.
dem::Material bench_glass();

// The bench's engine: paper Table 3's glass, heated 10 K above the reference temperature so
// that every bond carries load. Breaking: its finite sigma_f, so the failure check runs on every
// element each iteration; frozen: no check. Its team: `pinned` and `threads` > 0, exactly
// `threads` threads (Engine::pin_threads); else as a scenario's `threads` (Engine::set_threads:
// at most that many, 0 all CPUs, as many as measure fastest).
std::unique_ptr<dem::Engine> bench_engine_for(const dem::SampleGeometry& g, int threads, bool breaking, bool pinned);

// The bench cube of `elements` elements (the 10,000-in-2.2-mm element size), packed, or loaded
// from `sample_dir`/bench_<N>.h5 when that exists (and written there when it does not; empty:
// no folder). `loaded` tells which; `seconds` the time it took.
struct BenchSample {
  dem::SampleGeometry geometry;
  dem::SampleStats stats;
  bool loaded = false;
  double seconds = 0;
};
BenchSample bench_sample(std::size_t elements, const std::string& sample_dir);

}  // namespace thermodem
