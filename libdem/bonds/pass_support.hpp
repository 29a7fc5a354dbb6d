// What the bond pass (bond_pass.cpp) and the two-pass form (two_pass.cpp) share, internal to
// libdem/bonds: the loop instantiated with the beam evaluator and its ISA copies, the aligned
// rows, the threads' split, and the two-pass evaluation on a given team.
#pragma once

#include "thermodem/bonds/beam_evaluator.hpp"
#include "thermodem/bonds/bond_evaluation.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/core/isa.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dem::bond_pass {

using Evaluator = BeamEvaluator;
using Range = BondRange<Evaluator::Params>;
using Copies = IsaCopies<EvaluationKernel<Evaluator>, Range>;

// n rows of kRow doubles in `storage`, the first on a cache-line boundary (a row per line), all
// zero when the storage is (re)allocated.
inline double* rows_in(std::vector<double>& storage, std::size_t n) {
  if (storage.size() < kRow * (n + 1)) storage.assign(kRow * (n + 1), 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + ((kCacheLine - address % kCacheLine) % kCacheLine) / sizeof(double);
}

// Thread t's share [first, second) of n items split among nt threads: OpenMP's static split,
// written out so that the bond pass's plan and the pass itself cut at the same places.
inline std::pair<std::size_t, std::size_t> thread_range(std::size_t n, std::size_t t, std::size_t nt) {
  return {n * t / nt, n * (t + 1) / nt};
}

// Where the loop writes a whole evaluation: BondResults' ten arrays.
inline ResultPointers pointers_of(BondResults& r) {
  return {r.force_j.x.data(),  r.force_j.y.data(),  r.force_j.z.data(),  r.torque_i.x.data(), r.torque_i.y.data(),
          r.torque_i.z.data(), r.torque_j.x.data(), r.torque_j.y.data(), r.torque_j.z.data(), r.virial.data()};
}

// One range of the loop over bonds b with the elements' records, results to `out` at b - out_base.
inline Range range_of(const ElementStore& el, const BondStore& b, const double* records, const ResultPointers& out,
                      std::ptrdiff_t out_base, double dT) {
  return {b.i.data(), b.j.data(), b.broken.data(), records, static_cast<std::ptrdiff_t>(b.size()),
          Evaluator::params(el, b, dT), out, out_base, b.softening.data(),
          static_cast<std::ptrdiff_t>(b.softening.size())};
}

// The loop reads the bonds' triads and lengths at bonding: refuse bonds without them.
inline void require_geometry(const BondStore& bonds) {
  if (bonds.frame0.size() != bonds.size() || bonds.l0.size() != bonds.size())
    throw std::invalid_argument("bond loop: " + std::to_string(bonds.frame0.size()) + " triads and " +
                                std::to_string(bonds.l0.size()) + " lengths at bonding for " +
                                std::to_string(bonds.size()) + " bonds (derive_bond_geometry() not called)");
}

// evaluate_bonds() on `team` with instruction set `isa`, the records kept in `record_storage`
// (the bond pass's fallback for bonds not sorted by their i end reuses its own).
void evaluate_all(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, ThreadTeam& team,
                  int threads, Isa isa, std::vector<double>& record_storage);

}  // namespace dem::bond_pass
