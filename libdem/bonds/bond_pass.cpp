// The bond pass (BondPass, bonds/bond_loop.hpp) and the two-pass form (evaluate_bonds(),
// gather_bond_forces()): the generic loop of bonds/bond_evaluation.hpp over the cohesive beam's
// evaluator (bonds/beam_evaluator.hpp), one copy per instruction set (core/isa.hpp), and the
// scatter of its results to the elements: block by block into a per-thread scratch, each
// result added at once to its ends' sums in the fixed CSR order.
#include "bonds/beam_evaluator.hpp"
#include "bonds/bond_evaluation.hpp"
#include "bonds/bond_loop.hpp"
#include "core/isa.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace dem {
namespace {

using Evaluator = BeamEvaluator;
using Range = BondRange<Evaluator::Params>;
using Copies = IsaCopies<EvaluationKernel<Evaluator>, Range>;

// n rows of kRow doubles in `storage`, the first on a cache-line boundary (a row per line), all
// zero when the storage is (re)allocated.
double* rows_in(std::vector<double>& storage, std::size_t n) {
  if (storage.size() < kRow * (n + 1)) storage.assign(kRow * (n + 1), 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
  return storage.data() + ((kCacheLine - address % kCacheLine) % kCacheLine) / sizeof(double);
}

// Thread t's share [first, second) of n items split among nt threads: OpenMP's static split,
// written out so that the bond pass's plan and the pass itself cut at the same places.
std::pair<std::size_t, std::size_t> thread_range(std::size_t n, std::size_t t, std::size_t nt) {
  return {n * t / nt, n * (t + 1) / nt};
}

ResultPointers pointers_of(BondResults& r) {
  return {r.force_j.x.data(),  r.force_j.y.data(),  r.force_j.z.data(),  r.torque_i.x.data(), r.torque_i.y.data(),
          r.torque_i.z.data(), r.torque_j.x.data(), r.torque_j.y.data(), r.torque_j.z.data(), r.virial.data()};
}

Range range_of(const ElementStore& el, const BondStore& b, const double* records, const ResultPointers& out,
               std::ptrdiff_t out_base, double dT) {
  return {b.i.data(), b.j.data(), b.broken.data(), records, static_cast<std::ptrdiff_t>(b.size()),
          Evaluator::params(el, b, dT), out, out_base};
}

void require_geometry(const BondStore& bonds) {
  if (bonds.frame0.size() != bonds.size() || bonds.l0.size() != bonds.size())
    throw std::invalid_argument("bond loop: " + std::to_string(bonds.frame0.size()) + " triads and " +
                                std::to_string(bonds.l0.size()) + " lengths at bonding for " +
                                std::to_string(bonds.size()) + " bonds (derive_bond_geometry() not called)");
}
}  // namespace

namespace {
// evaluate_bonds() with the records kept in `record_storage`.
void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, ThreadTeam& team,
                    int threads, Isa isa, std::vector<double>& record_storage) {
  if (!isa_available(isa))
    throw std::invalid_argument(std::string("bond loop: this CPU lacks ") + isa_name(isa));
  require_geometry(bonds);
  out.resize(bonds.size());
  double* records = rows_in(record_storage, el.size());
  const Range a = range_of(el, bonds, records, pointers_of(out), 0, dT);
  const Copies::Range range = Copies::pick(isa);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bonds.size());
  team.run(n >= kParallelMinimum ? threads : 1, [&](std::size_t t, std::size_t nt) {
    // The static schedule's split of [0, n), so that each thread runs one vector loop.
    const auto [e_begin, e_end] = thread_range(el.size(), t, nt);
    Evaluator::pack(el, records, static_cast<std::ptrdiff_t>(e_begin), static_cast<std::ptrdiff_t>(e_end));
    team.barrier();
    const auto [begin, end] = thread_range(static_cast<std::size_t>(n), t, nt);
    range(a, static_cast<std::ptrdiff_t>(begin), static_cast<std::ptrdiff_t>(end));
  });
}
}  // namespace

void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, int threads,
                    Isa isa) {
  std::vector<double> record_storage;
  ThreadTeam team;
  evaluate_bonds(el, bonds, out, dT, team, threads, isa, record_storage);
}

void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, int threads) {
  evaluate_bonds(el, bonds, out, dT, threads, chosen_isa());
}

namespace {

// One element's gather: its bonds' buffers summed in CSR (bond-index) order. This order of the
// sums is the one every form of the pass keeps.
__attribute__((always_inline)) inline void gather_element(ElementStore& el, const BondResults& r, const Adjacency& adj,
                                                          double* virial_sum, std::ptrdiff_t e) {
  double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, w = 0;
  for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
    const std::uint32_t b = adj.entry[k] >> 1;
    const bool j_end = adj.entry[k] & 1u;
    const double sign = j_end ? 1.0 : -1.0;
    fx += sign * r.force_j.x[b];
    fy += sign * r.force_j.y[b];
    fz += sign * r.force_j.z[b];
    const Vec3Array& t = j_end ? r.torque_j : r.torque_i;
    tx += t.x[b];
    ty += t.y[b];
    tz += t.z[b];
    w += r.virial[b];
  }
  virial_sum[e] = w;
  el.force.x[e] = fx;
  el.force.y[e] = fy;
  el.force.z[e] = fz;
  el.torque.x[e] = tx;
  el.torque.y[e] = ty;
  el.torque.z[e] = tz;
}

// Elements per block of the bond pass: a block's bond results (80 bytes per bond, about seven
// bonds per element: 72 KiB of scratch per thread) stay within a core's L2. 128 to 1024 ran
// within the noise on both development machines; 128 keeps a small sample's memory per element
// low (2,000 elements on two threads: 943 bytes per element, 1,164 with 512).
constexpr std::size_t kGatherBlock = 128;
// Values set aside per slot: the force on j, the end's moment, the virial.
constexpr std::size_t kSlotValues = 7;
// The sums of the j end of the bond this many bonds ahead are prefetched for writing, into the
// next block too. 64 rather than 16 bonds ahead, and past the block's end: at 100k elements the
// first addition to a j end's row held 22 % of the sums' profile samples with 16 (4 % at 10k),
// and one thread took 5-8 % less time per iteration at 100k and 1M with 64, the same at 2k.
constexpr std::ptrdiff_t kScatterAhead = 64;

// One bond end's results into its slot: the force on j, the end's moment, the virial.
__attribute__((always_inline)) inline void set_aside(double* s, double fx, double fy, double fz, double tx, double ty,
                                                     double tz, double v) {
  s[0] = fx, s[1] = fy, s[2] = fz, s[3] = tx, s[4] = ty, s[5] = tz, s[6] = v;
}

// The pass adds each bond's results to its j end's row of partial sums (force, moment, virial:
// 64 bytes), so that a far j end costs one cache line, not seven of seven arrays. An element's
// sums are complete at its own turn; they go to the element arrays from there.
enum SumRow : std::ptrdiff_t { kSx, kSy, kSz, kTx, kTy, kTz, kW };

// The element arrays the pass writes.
struct SumPointers {
  double *fx, *fy, *fz, *tx, *ty, *tz, *w;
  __attribute__((always_inline)) void set(std::ptrdiff_t e, double sx, double sy, double sz, double mx, double my,
                                          double mz, double v) const {
    fx[e] = sx, fy[e] = sy, fz[e] = sz, tx[e] = mx, ty[e] = my, tz[e] = mz, w[e] = v;
  }
};

}  // namespace

void gather_bond_forces(ElementStore& el, const BondResults& results, const Adjacency& adj, double* virial_sum,
                        ThreadTeam& team, int threads) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
  team.run(n >= kParallelMinimum ? threads : 1, [&](std::ptrdiff_t t, std::ptrdiff_t nt) {
    for (std::ptrdiff_t e = n * t / nt; e < n * (t + 1) / nt; ++e) gather_element(el, results, adj, virial_sum, e);
  });
}

void gather_bond_forces(ElementStore& el, const BondResults& results, const Adjacency& adj, double* virial_sum,
                        int threads) {
  ThreadTeam team;
  gather_bond_forces(el, results, adj, virial_sum, team, threads);
}

// The split of the elements into thread ranges is OpenMP's static one, [n t / nt, n (t + 1) / nt).
// (A split with the same number of bonds per thread, by their i end, was tried: at 2k, 10k and
// 100k elements the second thread then took 18-60 % longer than the first, against 8-14 % one
// way or the other with this split.)
// Element e of thread t is late when one of its bonds has its i end before the range (it was
// evaluated by an earlier thread); a bond whose j end is beyond the range has a late j end.
// Each end of a bond at a late element gets a slot. Each thread fills its own run of slots in
// the order it meets them (bonds ascending, the j end before the i end), so that two threads
// never write one cache line (runs start on a multiple of 8 slots, 448 bytes); the sums read
// each late element's slots in CSR order through consume_slot_.
void BondPass::plan(const BondStore& bonds, const Adjacency& adj, std::size_t elements, int team) {
  const std::size_t n = elements;
  const auto nt = static_cast<std::size_t>(team);
  late_.assign(n, 0);
  late_elements_.clear();
  late_offset_.assign(1, 0);
  late_begin_.assign(nt + 1, 0);
  std::vector<std::uint32_t> entry_base(n, 0);  // a late element's first entry in consume_slot_
  std::size_t max_block = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const auto [e_begin, e_end] = thread_range(n, t, nt);
    const std::uint32_t mine = adj.first_bond[e_begin];
    late_begin_[t] = late_elements_.size();
    for (std::size_t e = e_begin; e < e_end; ++e) {
      if (adj.offset[e] < adj.offset[e + 1] && (adj.entry[adj.offset[e]] >> 1) < mine) {
        late_[e] = 1;
        entry_base[e] = late_offset_.back();
        late_elements_.push_back(static_cast<Index>(e));
        late_offset_.push_back(late_offset_.back() + (adj.offset[e + 1] - adj.offset[e]));
      }
    }
    for (std::size_t e0 = e_begin; e0 < e_end; e0 += kGatherBlock)
      max_block = std::max<std::size_t>(
          max_block, adj.first_bond[std::min(e0 + kGatherBlock, e_end)] - adj.first_bond[e0]);
  }
  late_begin_[nt] = late_elements_.size();
  // The fill order: a cursor per late element walks its entries in CSR order, which is bond order.
  std::vector<std::uint32_t> cursor(n, 0);
  consume_slot_.assign(late_offset_.back(), 0);
  production_begin_.assign(nt + 1, 0);
  std::uint32_t slot = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    slot = (slot + 7) / 8 * 8;
    production_begin_[t] = slot;
    const auto [e_begin, e_end] = thread_range(n, t, nt);
    for (std::uint32_t b = adj.first_bond[e_begin]; b < adj.first_bond[e_end]; ++b) {
      const Index i = bonds.i[b], j = bonds.j[b];
      if (late_[j]) consume_slot_[entry_base[j] + cursor[j]++] = slot++;
      if (late_[i]) consume_slot_[entry_base[i] + cursor[i]++] = slot++;
    }
  }
  production_begin_[nt] = slot;
  set_aside_.assign(kSlotValues * slot, 0.0);
  scratch_stride_ = (max_block + 7) / 8 * 8;
  scratch_.assign(nt, std::vector<double>(10 * scratch_stride_));
  team_ = team;
  elements_ = n;
  bond_count_ = bonds.size();
}

void BondPass::evaluate_and_gather(ElementStore& el, const BondStore& bonds, const Adjacency& adj, double* virial_sum,
                                   double dT, ThreadTeam& threads_team, int threads) {
  if (adj.first_bond.size() != el.size() + 1) {
    evaluate_bonds(el, bonds, fallback_, dT, threads_team, threads, chosen_isa(), record_storage_);
    gather_bond_forces(el, fallback_, adj, virial_sum, threads_team, threads);
    return;
  }
  require_geometry(bonds);
  const Copies::Range range = Copies::pick(chosen_isa());
  const int team = static_cast<std::ptrdiff_t>(bonds.size()) >= kParallelMinimum ? threads : 1;
  // Planned outside the parallel region, where an exception (memory) reaches the caller.
  if (team_ != team || elements_ != el.size() || bond_count_ != bonds.size()) plan(bonds, adj, el.size(), team);
  double* records = rows_in(record_storage_, el.size());
  double* rows = rows_in(sum_storage_, el.size());
  const SumPointers sum{el.force.x.data(),  el.force.y.data(),  el.force.z.data(), el.torque.x.data(),
                        el.torque.y.data(), el.torque.z.data(), virial_sum};
  threads_team.run(team, [&](std::ptrdiff_t t, int nt) {
    const auto [first, last] = thread_range(el.size(), static_cast<std::size_t>(t), static_cast<std::size_t>(nt));
    const auto e_begin = static_cast<std::ptrdiff_t>(first), e_end = static_cast<std::ptrdiff_t>(last);
    double* scratch = scratch_[static_cast<std::size_t>(t)].data();
    const std::size_t S = scratch_stride_;
    const ResultPointers out{scratch,         scratch + S,     scratch + 2 * S, scratch + 3 * S, scratch + 4 * S,
                             scratch + 5 * S, scratch + 6 * S, scratch + 7 * S, scratch + 8 * S, scratch + 9 * S};
    const Index* __restrict J = bonds.j.data();
    const std::uint8_t* __restrict late = late_.data();
    const std::uint32_t* __restrict first_bond = adj.first_bond.data();
    const auto bond_count = static_cast<std::ptrdiff_t>(bonds.size());  // how far the prefetches reach
    std::size_t slot = production_begin_[static_cast<std::size_t>(t)];
    double* __restrict aside = set_aside_.data();
    Evaluator::pack(el, records, e_begin, e_end);
    threads_team.barrier();  // every record is packed before any bond reads its ends'
    // Block by block: the bonds whose i end is in the block, into the scratch; then, element by
    // element, each of its bonds' results added to the bond's j end (whose sums so far hold its
    // bonds of lower index: they all have their i end before this element) and continued into
    // the element's own sums, which by then hold all its j-end bonds.
    for (std::ptrdiff_t e0 = e_begin; e0 < e_end; e0 += kGatherBlock) {
      const std::ptrdiff_t e1 = std::min<std::ptrdiff_t>(e0 + kGatherBlock, e_end);
      const std::ptrdiff_t b0 = first_bond[e0], b1 = first_bond[e1];
      range(range_of(el, bonds, records, out, b0, dT), b0, b1);
      for (std::ptrdiff_t e = e0; e < e1; ++e) {
        const bool e_late = late[e];
        double* own = rows + kRow * e;
        double sx = own[kSx], sy = own[kSy], sz = own[kSz], tx = own[kTx], ty = own[kTy], tz = own[kTz],
               w = own[kW];
        std::fill(own, own + kRow, 0.0);  // for the next pass (see sum_storage_)
        for (std::ptrdiff_t b = first_bond[e]; b < first_bond[e + 1]; ++b) {
          const std::ptrdiff_t k = b - b0;
          if (b + kScatterAhead < bond_count) {
            const Index ahead = J[b + kScatterAhead];
            __builtin_prefetch(rows + kRow * ahead, 1);
          }
          const double fx = out.fx[k], fy = out.fy[k], fz = out.fz[k], v = out.virial[k];
          const Index j = J[b];
          if (late[j]) {
            set_aside(aside + kSlotValues * slot++, fx, fy, fz, out.tjx[k], out.tjy[k], out.tjz[k], v);
          } else {
            double* __restrict r = rows + kRow * j;
            r[kSx] += fx;
            r[kSy] += fy;
            r[kSz] += fz;
            r[kTx] += out.tjx[k];
            r[kTy] += out.tjy[k];
            r[kTz] += out.tjz[k];
            r[kW] += v;
          }
          if (e_late) {
            set_aside(aside + kSlotValues * slot++, fx, fy, fz, out.tix[k], out.tiy[k], out.tiz[k], v);
          } else {
            sx -= fx;
            sy -= fy;
            sz -= fz;
            tx += out.tix[k];
            ty += out.tiy[k];
            tz += out.tiz[k];
            w += v;
          }
        }
        if (!e_late) sum.set(e, sx, sy, sz, tx, ty, tz, w);
      }
    }
    threads_team.barrier();
    // The late elements: their set-aside results, in CSR order.
    for (std::size_t l = late_begin_[static_cast<std::size_t>(t)]; l < late_begin_[static_cast<std::size_t>(t) + 1];
         ++l) {
      const Index e = late_elements_[l];
      double sx = 0, sy = 0, sz = 0, tx = 0, ty = 0, tz = 0, w = 0;
      const std::uint32_t* entry_slot = consume_slot_.data() + late_offset_[l];
      for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
        const double* s = aside + kSlotValues * entry_slot[k - adj.offset[e]];
        if (adj.entry[k] & 1u) {  // e is the bond's j end
          sx += s[0];
          sy += s[1];
          sz += s[2];
        } else {
          sx -= s[0];
          sy -= s[1];
          sz -= s[2];
        }
        tx += s[3];
        ty += s[4];
        tz += s[5];
        w += s[6];
      }
      sum.set(e, sx, sy, sz, tx, ty, tz, w);
    }
  });
}

std::size_t BondPass::memory_bytes() const {
  std::size_t n = late_.capacity() + late_elements_.capacity() * sizeof(Index) +
                  (late_offset_.capacity() + consume_slot_.capacity()) * sizeof(std::uint32_t) +
                  (late_begin_.capacity() + production_begin_.capacity()) * sizeof(std::size_t) +
                  (set_aside_.capacity() + record_storage_.capacity() + sum_storage_.capacity()) * sizeof(double);
  for (const auto& s : scratch_) n += s.capacity() * sizeof(double);
  for (const Vec3Array* a : {&fallback_.force_j, &fallback_.torque_i, &fallback_.torque_j})
    n += 3 * a->x.capacity() * sizeof(double);
  return n + fallback_.virial.capacity() * sizeof(double);
}

}  // namespace dem
