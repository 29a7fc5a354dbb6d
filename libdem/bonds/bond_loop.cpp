#include "bonds/bond_loop.hpp"

#include "bonds/cohesive_beam.hpp"
#include "core/isa.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace dem {
namespace {

// Raw views of the arrays the beam loop reads and writes: a loop over plain pointers is what
// the compiler vectorises (gathers for the element data, unit-stride for the bond data).
struct BeamArrays {
  const Index *i, *j;
  const std::uint8_t *type, *material, *broken;
  const double* rec;                    // the elements' records (ElementRecord), kRow per element
  const double* l0;                     // the bonds' lengths at bonding
  const double *f0w, *f0x, *f0y, *f0z;  // the bonds' triads at bonding
  const ElementStore* el;  // for the class table and the scalar reference of the fix-up pass
  const BondStore* bonds;
  // Results of bond b go to index b - out_base: the whole bond set (out_base 0) or a block's
  // scratch (out_base its first bond).
  double *fx, *fy, *fz;
  double *tix, *tiy, *tiz;
  double *tjx, *tjy, *tjz;
  double* virial;
  std::ptrdiff_t out_base;
  double dT;
};

// What the beam loop reads of an element, packed as one 64-byte record per element (position,
// orientation, radius), so that a bond's far j end is one cache line, not seven lines of seven
// arrays. The pass packs the records at its start from the element arrays (one stream over the
// elements) and reads nothing else of the elements.
constexpr std::ptrdiff_t kCacheLine = 64;  // bytes
// Doubles per row: an element's record, or its row of partial sums (SumRow, below).
constexpr std::ptrdiff_t kRow = kCacheLine / sizeof(double);
enum ElementRecord : std::ptrdiff_t { kPx, kPy, kPz, kQw, kQx, kQy, kQz, kRadius };

// Elements [begin, end) into their records.
void pack_records(const ElementStore& el, double* __restrict rec, std::ptrdiff_t begin, std::ptrdiff_t end) {
  const double *__restrict px = el.position.x.data(), *__restrict py = el.position.y.data(),
                           *__restrict pz = el.position.z.data();
  const double *__restrict qw = el.orientation.w.data(), *__restrict qx = el.orientation.x.data(),
                           *__restrict qy = el.orientation.y.data(), *__restrict qz = el.orientation.z.data();
  const double* __restrict radius = el.radius.data();
  for (std::ptrdiff_t e = begin; e < end; ++e) {
    double* r = rec + kRow * e;
    r[kPx] = px[e], r[kPy] = py[e], r[kPz] = pz[e];
    r[kQw] = qw[e], r[kQx] = qx[e], r[kQy] = qy[e], r[kQz] = qz[e];
    r[kRadius] = radius[e];
  }
}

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

// Where the beam loop writes: ten arrays of results.
struct ResultPointers {
  double *fx, *fy, *fz, *tix, *tiy, *tiz, *tjx, *tjy, *tjz, *virial;
};

ResultPointers pointers_of(BondResults& r) {
  return {r.force_j.x.data(),  r.force_j.y.data(),  r.force_j.z.data(),  r.torque_i.x.data(), r.torque_i.y.data(),
          r.torque_i.z.data(), r.torque_j.x.data(), r.torque_j.y.data(), r.torque_j.z.data(), r.virial.data()};
}

BeamArrays arrays_of(const ElementStore& el, const BondStore& b, const double* records, const ResultPointers& out,
                     std::ptrdiff_t out_base, double dT) {
  return {b.i.data(),
          b.j.data(),
          b.type.data(),
          b.material.data(),
          b.broken.data(),
          records,
          b.l0.data(),
          b.frame0.w.data(),
          b.frame0.x.data(),
          b.frame0.y.data(),
          b.frame0.z.data(),
          &el,
          &b,
          out.fx,
          out.fy,
          out.fz,
          out.tix,
          out.tiy,
          out.tiz,
          out.tjx,
          out.tjy,
          out.tjz,
          out.virial,
          out_base,
          dT};
}

// a where ma is all ones, or b where mb is: a select by bit masks (no branch).
__attribute__((always_inline)) inline double bits_or(double a, std::uint64_t ma, double b, std::uint64_t mb) {
  const std::uint64_t bits = (__builtin_bit_cast(std::uint64_t, a) & ma) | (__builtin_bit_cast(std::uint64_t, b) & mb);
  return __builtin_bit_cast(double, bits);
}
// v where the mask is all ones, +0 where it is zero.
__attribute__((always_inline)) inline double masked(double v, std::uint64_t mask) { return bits_or(v, mask, 0.0, 0); }

// A bond's stiffness and expansion from its class, its ends' radii and its initial length: a
// whole beam, or two half-beams in series, chosen by a mask (no branch on the class). The class
// table's entries are picked by selects among the three classes (gathers from a three-entry
// table do not vectorise with GCC 12).
struct ClassConstants {
  double alpha;
  beam_law::Stiffness k;
};
// v[cls] by bit masks: loads that do not depend on cls (hoisted out of the loop), no branch.
__attribute__((always_inline)) inline std::uint64_t pick3_bits(std::int64_t cls, std::uint64_t v0, std::uint64_t v1,
                                                              std::uint64_t v2) {
  const std::uint64_t m0 = -static_cast<std::uint64_t>(cls == 0), m1 = -static_cast<std::uint64_t>(cls == 1),
                      m2 = -static_cast<std::uint64_t>(cls == 2);
  return (v0 & m0) | (v1 & m1) | (v2 & m2);
}
__attribute__((always_inline)) inline double pick3(std::int64_t cls, const double (&v)[kBondClasses]) {
  return __builtin_bit_cast(double, pick3_bits(cls, __builtin_bit_cast(std::uint64_t, v[0]),
                                               __builtin_bit_cast(std::uint64_t, v[1]),
                                               __builtin_bit_cast(std::uint64_t, v[2])));
}
// Series = false leaves out the second half-beam: right whenever no bond can be of class 2
// (interface_offset 0), and six divisions fewer per bond.
template <bool Series = true>
__attribute__((always_inline)) inline ClassConstants class_constants(const BondClasses& c, std::int64_t cls, double radius_sum,
                                                                     double l0) {
  const beam_law::Stiffness a =
      beam_law::stiffness(pick3(cls, c.E_a), pick3(cls, c.G_a), pick3(cls, c.half_R_a) * radius_sum, l0);
  if constexpr (!Series) return {pick3(cls, c.alpha), a};
  const beam_law::Stiffness b =
      beam_law::stiffness(pick3(cls, c.E_b), pick3(cls, c.G_b), pick3(cls, c.half_R_b) * radius_sum, l0);
  const std::uint64_t s = pick3_bits(cls, c.series[0], c.series[1], c.series[2]);
  return {pick3(cls, c.alpha),
          {bits_or(beam_law::series(a.k_axial, b.k_axial), s, a.k_axial, ~s),
           bits_or(beam_law::series(a.k_bend, b.k_bend), s, a.k_bend, ~s),
           bits_or(beam_law::series(a.k_twist, b.k_twist), s, a.k_twist, ~s)}};
}

// The scalar reference for one bond: its constants k (bond_constants(), the triad by Eigen's
// FromTwoVectors) as cohesive_beam()'s arguments, and cohesive_beam()'s result (exact twist).
struct ReferenceBeam {
  BeamKinematics kinematics;
  BeamStiffness stiffness;
};
ReferenceBeam reference_beam(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                             double dT) {
  const Index i = bonds.i[b], j = bonds.j[b];
  return {{el.position.get(i), el.position.get(j), el.orientation.get(i), el.orientation.get(j), k.frame0},
          {k.l0 * (1.0 + k.alpha * dT), k.k_axial, k.k_bend, k.k_twist}};
}
BeamResult reference_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  const ReferenceBeam r = reference_beam(el, bonds, b, bond_constants(el, bonds, b), dT);
  return cohesive_beam(r.kinematics, r.stiffness);
}

// Re-evaluates, with the scalar reference, the intact bonds of [begin, end) that the vector pass
// could not finish: a twist ratio beyond the polynomial's range.
void fix_up_range(const BeamArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
  const ElementStore& el = *a.el;
  const BondStore& bonds = *a.bonds;
  for (std::ptrdiff_t b = begin; b < end; ++b) {
    if (bonds.broken[b]) continue;
    const BondConstants k = bond_constants(el, bonds, static_cast<std::size_t>(b));
    const ReferenceBeam ref = reference_beam(el, bonds, static_cast<std::size_t>(b), k, a.dT);
    const beam_law::In in = beam_input(ref.kinematics, ref.stiffness);
    if (twist_polynomial_applies(beam_law::twist_ratio(beam_law::kinematics(in)))) continue;
    const BeamResult r = cohesive_beam(ref.kinematics, ref.stiffness);
    const std::ptrdiff_t o = b - a.out_base;
    a.fx[o] = r.force_j.x();
    a.fy[o] = r.force_j.y();
    a.fz[o] = r.force_j.z();
    a.tix[o] = r.torque_i.x();
    a.tiy[o] = r.torque_i.y();
    a.tiz[o] = r.torque_i.z();
    a.tjx[o] = r.torque_j.x();
    a.tjy[o] = r.torque_j.y();
    a.tjz[o] = r.torque_j.z();
    a.virial[o] = r.virial;
  }
}

// Bonds are evaluated in chunks of kBondChunk; before one chunk runs, the records of the next
// chunk's j ends are prefetched, and the bond arrays two chunks ahead (prefetch_bond_data()).
// The i ends are a stream, which the hardware prefetcher covers. Prefetches change no result.
// 64 bonds rather than 256: the prefetches go out in bursts of a chunk's lines, and a core holds
// only a few dozen misses at once; at 100k elements, one thread took 3-5 % less time per
// iteration with 64 than with 256, and the same at 2k (BENCHMARKS.md).
constexpr std::ptrdiff_t kBondChunk = 64;
// Every j end, with no test. Once only the ends more than 64 elements past i were prefetched (3
// bonds in 10), and that test was a branch the core mispredicted. Without it, one thread takes
// the same time per iteration at 2k, 5 % less at 10k and 10-14 % less at 100k and 1M (medians of
// four alternating rounds, BENCHMARKS.md); a prefetch of a line already in L1 costs next to
// nothing.
__attribute__((always_inline)) inline void prefetch_ends(const BeamArrays& a, std::ptrdiff_t begin,
                                                         std::ptrdiff_t end) {
  for (std::ptrdiff_t b = begin; b < end; ++b) __builtin_prefetch(a.rec + kRow * a.j[b]);
}
// The bond arrays of bonds [begin, end), a line at a time. They are streams, but eleven at once
// besides the records and the scratch, more than the hardware prefetcher follows: without this,
// the triads' loads held about a quarter of the loop's profile samples at 100k elements.
__attribute__((always_inline)) inline void prefetch_bond_data(const BeamArrays& a, std::ptrdiff_t begin,
                                                              std::ptrdiff_t end) {
  for (std::ptrdiff_t b = begin; b < end; b += kCacheLine / sizeof(double))
    for (const double* v : {a.f0w, a.f0x, a.f0y, a.f0z, a.l0}) __builtin_prefetch(v + b);
  for (std::ptrdiff_t b = begin; b < end; b += kCacheLine / sizeof(Index))
    for (const Index* v : {a.i, a.j}) __builtin_prefetch(v + b);
  for (std::ptrdiff_t b = begin; b < end; b += kCacheLine)
    for (const std::uint8_t* v : {a.type, a.material, a.broken}) __builtin_prefetch(v + b);
}

// Bonds [begin, end): constants, then the beam law with the twist polynomial, vectorised across
// bonds. An intact bond outside the polynomial's range (|t| > 0.05, a twist of more than 5.7
// degrees: rare) is evaluated again afterwards, one at a time, by the scalar reference. Vector
// lanes and scalar code give the same bits, so neither the split between threads nor the one
// between vector lanes shows in the result.
template <bool Series>
__attribute__((always_inline)) inline void beam_range(const BeamArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
  // Every pointer in a local of its own: the vectoriser then sees plain arrays (through the
  // struct, each access reloads the pointer, and the loop stays scalar).
  const Index *__restrict I = a.i, *__restrict J = a.j;
  const std::uint8_t *__restrict type = a.type, *__restrict material = a.material, *__restrict broken = a.broken;
  const double *__restrict rec = a.rec, *__restrict L0 = a.l0;
  const double *__restrict f0w = a.f0w, *__restrict f0x = a.f0x, *__restrict f0y = a.f0y, *__restrict f0z = a.f0z;
  double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
  double *__restrict tix = a.tix, *__restrict tiy = a.tiy, *__restrict tiz = a.tiz;
  double *__restrict tjx = a.tjx, *__restrict tjy = a.tjy, *__restrict tjz = a.tjz;
  double* __restrict virial = a.virial;
  const BondClasses classes = a.bonds->classes;
  const double dT = a.dT;
  const std::ptrdiff_t base = a.out_base;
  std::uint64_t outside = 0;
  const std::ptrdiff_t bond_count = static_cast<std::ptrdiff_t>(a.bonds->size());  // how far the prefetches reach
  // Each chunk's end indices, class and keep mask are first staged as 64-bit values, so that
  // every value in the vector loop is 64 bits wide and GCC picks 8 lanes, one zmm register per
  // value. Reading the 8-bit flags and 32-bit indices in the loop made it pick 64 lanes: a
  // 55 KB loop body, 3,500 stack spills per pass, twice the 32 KB instruction cache. Staged,
  // the body is 5 KB.
  alignas(64) std::int64_t chunk_i[kBondChunk], chunk_j[kBondChunk], chunk_class[kBondChunk];
  alignas(64) std::uint64_t chunk_keep[kBondChunk];
  for (std::ptrdiff_t c0 = begin; c0 < end; c0 += kBondChunk) {
    const std::ptrdiff_t c1 = std::min(c0 + kBondChunk, end);
    for (std::ptrdiff_t b = c0; b < c1; ++b) {
      chunk_i[b - c0] = I[b];
      chunk_j[b - c0] = J[b];
      chunk_class[b - c0] = classes.class_of(type[b], material[b]);
      chunk_keep[b - c0] = -static_cast<std::uint64_t>(broken[b] == 0);
    }
    // Past `end` too (the pass's next block): prefetches read nothing the loop depends on.
    prefetch_ends(a, c1, std::min(c1 + kBondChunk, bond_count));
    // Two chunks ahead: prefetch_ends() reads the next chunk's ends.
    prefetch_bond_data(a, std::min(c1 + kBondChunk, bond_count), std::min(c1 + 2 * kBondChunk, bond_count));
    // ivdep, not omp simd: under omp simd, GCC 12 turns the beam law's local structs into
    // per-lane arrays and gives up; ivdep only lifts the gathers' alias doubt.
#pragma GCC ivdep
    for (std::ptrdiff_t b = c0; b < c1; ++b) {
      // Indices into the records, not pointers: GCC 12 gathers through the former only.
      const std::int64_t i = kRow * chunk_i[b - c0], j = kRow * chunk_j[b - c0];
      const std::int64_t cls = chunk_class[b - c0];
      const double l0 = L0[b];
      const ClassConstants k = class_constants<Series>(classes, cls, rec[i + kRadius] + rec[j + kRadius], l0);
      const beam_law::In in{rec[j + kPx] - rec[i + kPx],
                            rec[j + kPy] - rec[i + kPy],
                            rec[j + kPz] - rec[i + kPz],
                            {rec[i + kQw], rec[i + kQx], rec[i + kQy], rec[i + kQz]},
                            {rec[j + kQw], rec[j + kQx], rec[j + kQy], rec[j + kQz]},
                            {f0w[b], f0x[b], f0y[b], f0z[b]},
                            l0 * (1.0 + k.alpha * dT),
                            k.k.k_axial,
                            k.k.k_bend,
                            k.k.k_twist};
      const beam_law::Kinematics kin = beam_law::kinematics(in);
      const double t = beam_law::twist_ratio(kin);
      const beam_law::Out o = beam_law::forces(in, kin, twist_polynomial(t));
      const std::uint64_t keep = chunk_keep[b - c0];
      outside |= keep & -static_cast<std::uint64_t>(!twist_polynomial_applies(t));
      // Broken bonds write exact +0 (not 0 * result, which may be -0 or NaN). A bit mask rather
      // than a conditional: with a conditional, the compiler branches around the whole beam law
      // and the loop no longer vectorises.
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
  }
  if (outside) fix_up_range(a, begin, end);
}

// The beam loop as IsaCopies' kernel (core/isa.hpp): one copy per instruction set, each with a
// variant without series beams, for runs where no bond is one.
struct BeamKernel {
  __attribute__((always_inline)) static void run(const BeamArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    if (a.bonds->classes.interface_offset != 0)
      beam_range<true>(a, begin, end);
    else
      beam_range<false>(a, begin, end);
  }
};
using BeamCopies = IsaCopies<BeamKernel, BeamArrays>;

}  // namespace

BondClasses bond_classes(const std::vector<Material>& materials, bool series_interfaces) {
  if (materials.empty()) throw std::invalid_argument("bond classes: no material given");
  const Material& m = materials[0];
  const Material& p = materials.size() > 1 ? materials[1] : materials[0];
  BondClasses c;
  auto set = [&c](int cls, const Material& a, const Material& b, double alpha, bool series) {
    c.E_a[cls] = a.E_mu_Pa;
    c.G_a[cls] = a.shear_modulus();
    c.half_R_a[cls] = a.R_mu * 0.5;
    c.E_b[cls] = b.E_mu_Pa;
    c.G_b[cls] = b.shear_modulus();
    c.half_R_b[cls] = b.R_mu * 0.5;
    c.alpha[cls] = alpha;
    c.series[cls] = series ? ~std::uint64_t{0} : 0;
  };
  set(0, m, m, m.alpha_mu_per_K, false);
  set(1, p, p, p.alpha_mu_per_K, false);
  set(2, m, p, 0.5 * (m.alpha_mu_per_K + p.alpha_mu_per_K), true);
  c.interface_offset = series_interfaces ? 2 : 0;
  return c;
}

BondConstants bond_constants(const ElementStore& el, const BondStore& bonds, std::size_t b) {
  const Index i = bonds.i[b], j = bonds.j[b];
  const Vec3 xi = el.reference_position.get(i), xj = el.reference_position.get(j);
  const Vec3 d0 = xj - xi;
  BondConstants k;
  k.l0 = beam_law::length(d0.x(), d0.y(), d0.z());
  const ClassConstants c = class_constants(bonds.classes, bonds.classes.class_of(bonds.type[b], bonds.material[b]),
                                           el.radius[i] + el.radius[j], k.l0);
  k.alpha = c.alpha;
  k.k_axial = c.k.k_axial;
  k.k_bend = c.k.k_bend;
  k.k_twist = c.k.k_twist;
  k.frame0 = beam_frame0(xi, xj);
  return k;
}

void derive_bond_geometry(const ElementStore& el, BondStore& bonds) {
  bonds.frame0.resize_identity(bonds.size());
  bonds.l0.assign(bonds.size(), 0.0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const BondConstants k = bond_constants(el, bonds, b);  // the scalar reference's own, so the same bits
    bonds.frame0.set(b, k.frame0);
    bonds.l0[b] = k.l0;
  }
}

namespace {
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
  const BeamArrays a = arrays_of(el, bonds, records, pointers_of(out), 0, dT);
  const BeamCopies::Range range = BeamCopies::pick(isa);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bonds.size());
  team.run(n >= kParallelMinimum ? threads : 1, [&](std::size_t t, std::size_t nt) {
    // The static schedule's split of [0, n), so that each thread runs one vector loop.
    const auto [e_begin, e_end] = thread_range(el.size(), t, nt);
    pack_records(el, records, static_cast<std::ptrdiff_t>(e_begin), static_cast<std::ptrdiff_t>(e_end));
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

BeamResult bond_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT) {
  if (bonds.broken[b]) return BeamResult{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, 0.0};
  return reference_result(el, bonds, b, dT);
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
  const BeamCopies::Range range = BeamCopies::pick(chosen_isa());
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
    pack_records(el, records, e_begin, e_end);
    threads_team.barrier();  // every record is packed before any bond reads its ends'
    // Block by block: the bonds whose i end is in the block, into the scratch; then, element by
    // element, each of its bonds' results added to the bond's j end (whose sums so far hold its
    // bonds of lower index: they all have their i end before this element) and continued into
    // the element's own sums, which by then hold all its j-end bonds.
    for (std::ptrdiff_t e0 = e_begin; e0 < e_end; e0 += kGatherBlock) {
      const std::ptrdiff_t e1 = std::min<std::ptrdiff_t>(e0 + kGatherBlock, e_end);
      const std::ptrdiff_t b0 = first_bond[e0], b1 = first_bond[e1];
      range(arrays_of(el, bonds, records, out, b0, dT), b0, b1);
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

double bond_energy(const ElementStore& el, const BondStore& bonds, double dT) {
  double u = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (!bonds.broken[b]) u += reference_result(el, bonds, b, dT).energy;
  return u;
}

}  // namespace dem
