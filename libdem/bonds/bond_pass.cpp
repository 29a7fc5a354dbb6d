// The bond pass (BondPass, bonds/bond_loop.hpp): the generic loop of bonds/bond_evaluation.hpp
// over the cohesive beam's evaluator, block by block into a per-thread scratch, each result
// added at once to its ends' sums in the fixed CSR order (the plan of the split between threads
// and the late elements' slots below). The two-pass form: two_pass.cpp.
#include "thermodem/bonds/pass_support.hpp"

#include <algorithm>

namespace dem {

using namespace bond_pass;

namespace {

// Elements per block of the bond pass: a block's bond results (80 bytes per bond, about seven
// bonds per element: 72 KiB of scratch per thread) stay within a core's L2. 128 to 1024 ran
// within the noise on both development machines; 128 keeps a small sample's memory per element
// low (2,000 elements on two threads: 943 bytes per element, 1,164 with 512).
constexpr std::size_t kGatherBlock = 128;
// Ranges of the plan per member of the team (one member: one range). Each range boundary makes
// the elements just after it late (their bonds' results set aside: 9.5 % of the elements at 2k
// with 2 ranges, 18 % with 4; 5.7 and 11 % at 10k), but a member descheduled inside a range
// holds up the pass only for that range. On the quiet 2-core VM with a core kept busy, 2
// threads against 1 were 1.02 at 2k and 1.21 at 10k with 2 ranges per member, 0.96 and 1.12
// with 1 (bench-threads --seconds 2; quiet, 2 threads ran the same within the noise).
constexpr std::size_t kRangesPerMember = 2;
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

// One pass's inputs and outputs.
struct BondPass::Pass {
  const ElementStore& el;
  const BondStore& bonds;
  const Adjacency& adj;
  Copies::Range range;  // the beam loop in the chosen instruction set
  double* records;      // the elements' records the beam loop reads
  double* rows;         // the elements' sum rows
  SumPointers sum;
  double dT;
};

// The elements are split into kRangesPerMember ranges per member, [n t / nt, n (t + 1) / nt) for
// nt ranges, and each range is a chunk of the team's chunk jobs (ThreadTeam::for_chunks): member
// 0 starts from the first range, the workers from the last, and a member the OS has descheduled
// leaves its ranges to the others (a range carries its own slots; the scratch is the member's).
// (A split with the same number of bonds per thread, by their i end, was tried: at 2k, 10k and
// 100k elements the second thread then took 18-60 % longer than the first, against 8-14 % one
// way or the other with this split.)
// Element e of range t is late when one of its bonds has its i end before the range (it was
// evaluated in an earlier range); a bond whose j end is beyond the range has a late j end.
// Each end of a bond at a late element gets a slot. Each range fills its own run of slots in
// the order it meets them (bonds ascending, the j end before the i end), so that two members
// never write one cache line (runs start on a multiple of 8 slots, 448 bytes); the sums read
// each late element's slots in CSR order through consume_slot_.
void BondPass::plan(const BondStore& bonds, const Adjacency& adj, std::size_t elements, int team) {
  const std::size_t n = elements;
  const std::size_t nt = team > 1 ? static_cast<std::size_t>(team) * kRangesPerMember : 1;  // ranges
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
  scratch_.assign(static_cast<std::size_t>(team), std::vector<double>(10 * scratch_stride_));
  team_ = team;
  elements_ = n;
  bond_count_ = bonds.size();
}

void BondPass::evaluate_and_gather(ElementStore& el, const BondStore& bonds, const Adjacency& adj, double* virial_sum,
                                   double dT, ThreadTeam& threads_team, int threads) {
  if (adj.first_bond.size() != el.size() + 1) {
    evaluate_all(el, bonds, fallback_, dT, threads_team, threads, chosen_isa(), record_storage_);
    gather_bond_forces(el, fallback_, adj, virial_sum, threads_team, threads);
    return;
  }
  require_geometry(bonds);
  const int team = static_cast<std::ptrdiff_t>(bonds.size()) >= kParallelMinimum ? threads : 1;
  // Planned outside the parallel region, where an exception (memory) reaches the caller.
  if (team_ != team || elements_ != el.size() || bond_count_ != bonds.size()) plan(bonds, adj, el.size(), team);
  const Pass p{el,
               bonds,
               adj,
               Copies::pick(chosen_isa()),
               rows_in(record_storage_, el.size()),
               rows_in(sum_storage_, el.size()),
               {el.force.x.data(), el.force.y.data(), el.force.z.data(), el.torque.x.data(), el.torque.y.data(),
                el.torque.z.data(), virial_sum},
               dT};
  // Each of the plan's ranges is a chunk: its records packed, then (every record packed
  // before any bond reads its ends') its bonds, then its late elements' sums.
  const std::size_t K = late_begin_.size() - 1;
  threads_team.for_chunks(team, K, [&](std::size_t c, int) {
    const auto [first, last] = thread_range(el.size(), c, K);
    Evaluator::pack(el, p.records, static_cast<std::ptrdiff_t>(first), static_cast<std::ptrdiff_t>(last));
  });
  threads_team.for_chunks(team, K, [&](std::size_t c, int member) { gather_range(p, c, member); });
  threads_team.for_chunks(team, K, [&](std::size_t c, int) { sum_late(p, c); });
}

// Range c of the plan on member `member`'s scratch. Block by block: the bonds whose i end is in
// the block, into the scratch; then, element by element, each of its bonds' results added to the
// bond's j end (whose sums so far hold its bonds of lower index: they all have their i end before
// this element) and continued into the element's own sums, which by then hold all its j-end bonds.
void BondPass::gather_range(const Pass& p, std::size_t c, int member) {
  const ElementStore& el = p.el;
  const BondStore& bonds = p.bonds;
  double* rows = p.rows;
  const auto [first, last] = thread_range(el.size(), c, late_begin_.size() - 1);
  const auto e_begin = static_cast<std::ptrdiff_t>(first), e_end = static_cast<std::ptrdiff_t>(last);
  double* scratch = scratch_[static_cast<std::size_t>(member)].data();
  const std::size_t S = scratch_stride_;
  const ResultPointers out{scratch,         scratch + S,     scratch + 2 * S, scratch + 3 * S, scratch + 4 * S,
                           scratch + 5 * S, scratch + 6 * S, scratch + 7 * S, scratch + 8 * S, scratch + 9 * S};
  const std::uint32_t* __restrict first_bond = p.adj.first_bond.data();
  std::size_t slot = production_begin_[c];
  const Index* __restrict J = bonds.j.data();
  const std::uint8_t* __restrict late = late_.data();
  const auto bond_count = static_cast<std::ptrdiff_t>(bonds.size());  // how far the prefetches reach
  double* __restrict aside = set_aside_.data();
  for (std::ptrdiff_t e0 = e_begin; e0 < e_end; e0 += kGatherBlock) {
    const std::ptrdiff_t e1 = std::min<std::ptrdiff_t>(e0 + kGatherBlock, e_end);
    const std::ptrdiff_t b0 = first_bond[e0], b1 = first_bond[e1];
    p.range(range_of(el, bonds, p.records, out, b0, p.dT), b0, b1);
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
      if (!e_late) p.sum.set(e, sx, sy, sz, tx, ty, tz, w);
    }
  }
}

// The late elements of range c: their set-aside results, in CSR order.
void BondPass::sum_late(const Pass& p, std::size_t c) {
  const Adjacency& adj = p.adj;
  const double* aside = set_aside_.data();
  for (std::size_t l = late_begin_[c]; l < late_begin_[c + 1]; ++l) {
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
    p.sum.set(e, sx, sy, sz, tx, ty, tz, w);
  }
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
