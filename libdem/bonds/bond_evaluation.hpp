// The generic half of the bond loop (internal to libdem/bonds): bonds [begin, end) evaluated by
// a bond law given as an evaluator, vectorised across bonds, in chunks with the next chunk's far
// ends prefetched, into ten result arrays. The bond pass (bond_pass.cpp) runs it block by block
// and scatters the results to the elements; the two-pass form runs it over all bonds.
//
// An evaluator (bonds/beam_evaluator.hpp: the cohesive beam) provides, HOOMD-blue's shape:
//   Params                     what it reads besides the records: its per-bond streams, tables
//   params(el, bonds, dT)      them for one pass
//   pack(el, rec, begin, end)  the records of elements [begin, end): what a bond reads of its
//                              ends, one 64-byte row (kRow doubles) per element
//   stage(params, b)           a 64-bit value per bond, staged with the chunk's ends
//   prefetch(params, b0, b1)   its per-bond streams of bonds [b0, b1)
//   fast(params)               whether Lanes<true, .> serves every bond of the pass
//   field(params)              whether the pass reads a per-bond field (Lanes<., true>)
//   Lanes<Fast, Field>(params) the law on one lane: operator()(rec, i, j, b, staged) -> BondOut,
//                              its `final` false where the lane cannot give the exact result
//   fix_up(params, out, base, b)  intact bond b, which its lane did not finish, by the scalar
//                              reference
// Every lane gives the bits of the scalar reference (IEEE operations in one fixed order, no
// contraction), so neither the split between threads nor the one between lanes shows.
#pragma once

#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/types.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace dem {

// Rows of the records and of the partial sums: one cache line each.
constexpr std::ptrdiff_t kCacheLine = 64;  // bytes
constexpr std::ptrdiff_t kRow = kCacheLine / sizeof(double);

// One bond's results: the force on j (on i it is the opposite), the moments on each end, the
// virial r_ij . f_i; `final` false where the lane could not give the exact result.
struct BondOut {
  double fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, virial;
  bool final;
};

// Where a range's results go: ten arrays, bond b at index b - base.
struct ResultPointers {
  double *fx, *fy, *fz, *tix, *tiy, *tiz, *tjx, *tjy, *tjz, *virial;
};

// a where ma is all ones, or b where mb is: a select by bit masks (no branch).
__attribute__((always_inline)) inline double bits_or(double a, std::uint64_t ma, double b, std::uint64_t mb) {
  const std::uint64_t bits = (__builtin_bit_cast(std::uint64_t, a) & ma) | (__builtin_bit_cast(std::uint64_t, b) & mb);
  return __builtin_bit_cast(double, bits);
}
// v where the mask is all ones, +0 where it is zero.
__attribute__((always_inline)) inline double masked(double v, std::uint64_t mask) { return bits_or(v, mask, 0.0, 0); }

// What one range of the loop reads and writes.
template <class Params>
struct BondRange {
  const Index *i, *j;
  const std::uint8_t* broken;
  const double* rec;         // the elements' records, kRow doubles each
  std::ptrdiff_t bond_count;  // how far the prefetches may reach
  Params params;             // the evaluator's
  ResultPointers out;
  std::ptrdiff_t out_base;   // bond b's results at index b - out_base
  const SofteningBond* softening;  // the bonds in the softening law, sorted by bond
  std::ptrdiff_t softening_count;
};

// The softening bonds' results among [c0, c1), from entry s on (the first with bond >= c0),
// scaled by their 1 - d; returns the first entry past c1. A bond in no entry keeps its bits.
template <class Params>
inline std::ptrdiff_t scale_softening(const BondRange<Params>& a, std::ptrdiff_t s, std::ptrdiff_t c1) {
  const ResultPointers& o = a.out;
  for (; s < a.softening_count && static_cast<std::ptrdiff_t>(a.softening[s].bond) < c1; ++s) {
    const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(a.softening[s].bond) - a.out_base;
    const double keep = a.softening[s].keep;
    for (double* v : {o.fx, o.fy, o.fz, o.tix, o.tiy, o.tiz, o.tjx, o.tjy, o.tjz, o.virial}) v[k] *= keep;
  }
  return s;
}

// The first softening entry with bond >= b.
template <class Params>
inline std::ptrdiff_t first_softening(const BondRange<Params>& a, std::ptrdiff_t b) {
  const SofteningBond* it = std::lower_bound(a.softening, a.softening + a.softening_count, b,
                                             [](const SofteningBond& x, std::ptrdiff_t v) {
                                               return static_cast<std::ptrdiff_t>(x.bond) < v;
                                             });
  return it - a.softening;
}

// Bonds are evaluated in chunks of kBondChunk; before one chunk runs, the records of the next
// chunk's j ends are prefetched, and the bond arrays two chunks ahead. The i ends are a stream,
// which the hardware prefetcher covers. Prefetches change no result. 64 bonds rather than 256:
// the prefetches go out in bursts of a chunk's lines, and a core holds only a few dozen misses
// at once (BENCHMARKS.md: 3-5 % less time per iteration at 100k elements, the same at 2k).
constexpr std::ptrdiff_t kBondChunk = 64;

// Every j end's record, with no test (a test of the distance was a branch the core mispredicted;
// a prefetch of a line already in L1 costs next to nothing: BENCHMARKS.md).
__attribute__((always_inline)) inline void prefetch_ends(const double* rec, const Index* j, std::ptrdiff_t begin,
                                                         std::ptrdiff_t end) {
  for (std::ptrdiff_t b = begin; b < end; ++b) __builtin_prefetch(rec + kRow * j[b]);
}

// The loop's own bond streams (ends, broken flags) of bonds [begin, end), a line at a time: with
// the evaluator's they are more streams at once than the hardware prefetcher follows.
template <class Params>
__attribute__((always_inline)) inline void prefetch_bond_streams(const BondRange<Params>& a, std::ptrdiff_t begin,
                                                                 std::ptrdiff_t end) {
  for (std::ptrdiff_t b = begin; b < end; b += kCacheLine / sizeof(Index))
    for (const Index* v : {a.i, a.j}) __builtin_prefetch(v + b);
  for (std::ptrdiff_t b = begin; b < end; b += kCacheLine) __builtin_prefetch(a.broken + b);
}

// Bonds [begin, end) of `a` through the evaluator's lanes L; broken bonds write exact +0, softening
// bonds are scaled by their 1 - d after their chunk. An intact
// bond a lane could not finish is evaluated again, after its chunk, by Evaluator::fix_up: only
// that bond (a damaged sample has such bonds in most blocks, near its cracks; redoing whole
// ranges for one of them made a cracked 10,000-element run several times slower).
template <class Evaluator, class L>
__attribute__((always_inline)) inline void evaluate_range(const BondRange<typename Evaluator::Params>& a,
                                                          std::ptrdiff_t begin, std::ptrdiff_t end) {
  // Every pointer in a local of its own: the vectoriser then sees plain arrays (through the
  // struct, each access reloads the pointer, and the loop stays scalar). The lanes object is a
  // local too, its pointers scalars after scalar replacement.
  const Index *__restrict I = a.i, *__restrict J = a.j;
  const std::uint8_t* __restrict broken = a.broken;
  const double* __restrict rec = a.rec;
  double *__restrict fx = a.out.fx, *__restrict fy = a.out.fy, *__restrict fz = a.out.fz;
  double *__restrict tix = a.out.tix, *__restrict tiy = a.out.tiy, *__restrict tiz = a.out.tiz;
  double *__restrict tjx = a.out.tjx, *__restrict tjy = a.out.tjy, *__restrict tjz = a.out.tjz;
  double* __restrict virial = a.out.virial;
  const L lanes(a.params);
  const std::ptrdiff_t base = a.out_base, bond_count = a.bond_count;
  std::ptrdiff_t soft = a.softening_count > 0 ? first_softening(a, begin) : 0;
  // Each chunk's end indices, staged value and keep mask are first staged as 64-bit values, so
  // that every value in the vector loop is 64 bits wide and GCC picks 8 lanes, one zmm register
  // per value. Reading the 8-bit flags and 32-bit indices in the loop made it pick 64 lanes: a
  // 55 KB loop body, 3,500 stack spills per pass, twice the 32 KB instruction cache. Staged,
  // the body is 5 KB.
  alignas(64) std::int64_t chunk_i[kBondChunk], chunk_j[kBondChunk], chunk_stage[kBondChunk];
  alignas(64) std::uint64_t chunk_keep[kBondChunk], chunk_redo[kBondChunk];
  for (std::ptrdiff_t c0 = begin; c0 < end; c0 += kBondChunk) {
    const std::ptrdiff_t c1 = std::min(c0 + kBondChunk, end);
    for (std::ptrdiff_t b = c0; b < c1; ++b) {
      chunk_i[b - c0] = I[b];
      chunk_j[b - c0] = J[b];
      chunk_stage[b - c0] = Evaluator::stage(a.params, b);
      chunk_keep[b - c0] = -static_cast<std::uint64_t>(broken[b] == 0);
    }
    // Past `end` too (the pass's next block): prefetches read nothing the loop depends on.
    prefetch_ends(rec, J, c1, std::min(c1 + kBondChunk, bond_count));
    // Two chunks ahead: prefetch_ends() reads the next chunk's ends.
    const std::ptrdiff_t p0 = std::min(c1 + kBondChunk, bond_count), p1 = std::min(c1 + 2 * kBondChunk, bond_count);
    Evaluator::prefetch(a.params, p0, p1);
    prefetch_bond_streams(a, p0, p1);
    std::uint64_t redo_any = 0;
    // ivdep, not omp simd: under omp simd, GCC 12 turns the law's local structs into per-lane
    // arrays and gives up; ivdep only lifts the gathers' alias doubt.
#pragma GCC ivdep
    for (std::ptrdiff_t b = c0; b < c1; ++b) {
      // Indices into the records, not pointers: GCC 12 gathers through the former only.
      const BondOut o = lanes(rec, kRow * chunk_i[b - c0], kRow * chunk_j[b - c0], b, chunk_stage[b - c0]);
      const std::uint64_t keep = chunk_keep[b - c0];
      const std::uint64_t redo = keep & -static_cast<std::uint64_t>(!o.final);
      chunk_redo[b - c0] = redo;
      redo_any |= redo;
      // A bit mask rather than a conditional: with a conditional, the compiler branches around
      // the whole law and the loop no longer vectorises.
      fx[b - base] = masked(o.fx, keep);
      fy[b - base] = masked(o.fy, keep);
      fz[b - base] = masked(o.fz, keep);
      tix[b - base] = masked(o.tix, keep);
      tiy[b - base] = masked(o.tiy, keep);
      tiz[b - base] = masked(o.tiz, keep);
      tjx[b - base] = masked(o.tjx, keep);
      tjy[b - base] = masked(o.tjy, keep);
      tjz[b - base] = masked(o.tjz, keep);
      virial[b - base] = masked(o.virial, keep);
    }
    if (redo_any)
      for (std::ptrdiff_t b = c0; b < c1; ++b)
        if (chunk_redo[b - c0]) Evaluator::fix_up(a.params, a.out, base, b);
    if (soft < a.softening_count) soft = scale_softening(a, soft, c1);
  }
}

// evaluate_range as an IsaCopies kernel (core/isa.hpp): one copy per instruction set, each with
// the evaluator's fast lanes and its general ones, each with and without a per-bond field.
template <class Evaluator>
struct EvaluationKernel {
  __attribute__((always_inline)) static void run(const BondRange<typename Evaluator::Params>& a, std::ptrdiff_t begin,
                                                 std::ptrdiff_t end) {
    const bool fast = Evaluator::fast(a.params);
    if (Evaluator::field(a.params)) {
      if (fast)
        evaluate_range<Evaluator, typename Evaluator::template Lanes<true, true>>(a, begin, end);
      else
        evaluate_range<Evaluator, typename Evaluator::template Lanes<false, true>>(a, begin, end);
    } else if (fast) {
      evaluate_range<Evaluator, typename Evaluator::template Lanes<true>>(a, begin, end);
    } else {
      evaluate_range<Evaluator, typename Evaluator::template Lanes<false>>(a, begin, end);
    }
  }
};

}  // namespace dem
