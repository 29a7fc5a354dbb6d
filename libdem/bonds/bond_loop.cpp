#include "bonds/bond_loop.hpp"

#include "bonds/cohesive_beam.hpp"

#include <omp.h>

#include <stdexcept>

namespace dem {
namespace {

// Raw views of the arrays the beam loop reads and writes: a loop over plain pointers is what
// the compiler vectorises (gathers for the element data, unit-stride for the bond data).
struct BeamArrays {
  const Index* __restrict i;
  const Index* __restrict j;
  const std::uint8_t* __restrict broken;
  const double *__restrict px, *__restrict py, *__restrict pz;
  const double *__restrict qw, *__restrict qx, *__restrict qy, *__restrict qz;
  const double *__restrict f0w, *__restrict f0x, *__restrict f0y, *__restrict f0z;
  const double *__restrict l0, *__restrict alpha, *__restrict k_axial, *__restrict k_bend, *__restrict k_twist;
  double *__restrict fx, *__restrict fy, *__restrict fz;
  double *__restrict tix, *__restrict tiy, *__restrict tiz;
  double *__restrict tjx, *__restrict tjy, *__restrict tjz;
  double* __restrict virial;
  double dT;
};

BeamArrays arrays_of(const ElementStore& el, BondStore& b, double dT) {
  return {b.i.data(),          b.j.data(),          b.broken.data(),    el.position.x.data(),
          el.position.y.data(), el.position.z.data(), el.orientation.w.data(), el.orientation.x.data(),
          el.orientation.y.data(), el.orientation.z.data(), b.frame0.w.data(), b.frame0.x.data(),
          b.frame0.y.data(),   b.frame0.z.data(),   b.l0.data(),        b.alpha.data(),
          b.k_axial.data(),    b.k_bend.data(),     b.k_twist.data(),   b.force_j.x.data(),
          b.force_j.y.data(),  b.force_j.z.data(),  b.torque_i.x.data(), b.torque_i.y.data(),
          b.torque_i.z.data(), b.torque_j.x.data(), b.torque_j.y.data(), b.torque_j.z.data(),
          b.virial.data(),     dT};
}

__attribute__((always_inline)) inline beam_law::In beam_input(const BeamArrays& a, std::ptrdiff_t b) {
  const Index i = a.i[b], j = a.j[b];
  return {a.px[j] - a.px[i],
          a.py[j] - a.py[i],
          a.pz[j] - a.pz[i],
          {a.qw[i], a.qx[i], a.qy[i], a.qz[i]},
          {a.qw[j], a.qx[j], a.qy[j], a.qz[j]},
          {a.f0w[b], a.f0x[b], a.f0y[b], a.f0z[b]},
          a.l0[b] * (1.0 + a.alpha[b] * a.dT),
          a.k_axial[b],
          a.k_bend[b],
          a.k_twist[b]};
}

// v where the mask is all ones, +0 where it is zero.
__attribute__((always_inline)) inline double masked(double v, std::uint64_t mask) {
  return __builtin_bit_cast(double, __builtin_bit_cast(std::uint64_t, v) & mask);
}

__attribute__((always_inline)) inline void store(const BeamArrays& a, std::ptrdiff_t b, const beam_law::Out& o,
                                                 bool intact) {
  // Broken bonds write exact zeros (not 0 * result, which may be -0 or NaN).
  a.fx[b] = intact ? o.fx : 0.0;
  a.fy[b] = intact ? o.fy : 0.0;
  a.fz[b] = intact ? o.fz : 0.0;
  a.tix[b] = intact ? o.tix : 0.0;
  a.tiy[b] = intact ? o.tiy : 0.0;
  a.tiz[b] = intact ? o.tiz : 0.0;
  a.tjx[b] = intact ? o.tjx : 0.0;
  a.tjy[b] = intact ? o.tjy : 0.0;
  a.tjz[b] = intact ? o.tjz : 0.0;
  a.virial[b] = intact ? o.virial : 0.0;
}

// Bonds [begin, end): the beam law with the twist polynomial, vectorised across bonds. An
// intact bond whose twist ratio lies outside the polynomial's range (|t| > 0.05, a twist of
// more than 5.7 degrees: rare) is evaluated again, afterwards, with the exact twist. The vector
// lanes and the scalar code give the same bits, so the split of the range between threads and
// vector lanes does not show in the result.
__attribute__((always_inline)) inline void beam_range(const BeamArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
  // Every pointer in a local of its own: the vectoriser then sees plain arrays (through the
  // struct, each access reloads the pointer, and the loop stays scalar).
  const Index *__restrict I = a.i, *__restrict J = a.j;
  const std::uint8_t* __restrict broken = a.broken;
  const double *__restrict px = a.px, *__restrict py = a.py, *__restrict pz = a.pz;
  const double *__restrict qw = a.qw, *__restrict qx = a.qx, *__restrict qy = a.qy, *__restrict qz = a.qz;
  const double *__restrict f0w = a.f0w, *__restrict f0x = a.f0x, *__restrict f0y = a.f0y, *__restrict f0z = a.f0z;
  const double *__restrict l0 = a.l0, *__restrict alpha = a.alpha, *__restrict ka = a.k_axial,
               *__restrict kb = a.k_bend, *__restrict kt = a.k_twist;
  double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
  double *__restrict tix = a.tix, *__restrict tiy = a.tiy, *__restrict tiz = a.tiz;
  double *__restrict tjx = a.tjx, *__restrict tjy = a.tjy, *__restrict tjz = a.tjz;
  double* __restrict virial = a.virial;
  const double dT = a.dT;
  int outside = 0;
#pragma GCC ivdep
  for (std::ptrdiff_t b = begin; b < end; ++b) {
    // Signed 32-bit indices: the form the gather instructions take (element counts < 2^31).
    const std::int32_t i = static_cast<std::int32_t>(I[b]), j = static_cast<std::int32_t>(J[b]);
    const beam_law::In in{px[j] - px[i],
                          py[j] - py[i],
                          pz[j] - pz[i],
                          {qw[i], qx[i], qy[i], qz[i]},
                          {qw[j], qx[j], qy[j], qz[j]},
                          {f0w[b], f0x[b], f0y[b], f0z[b]},
                          l0[b] * (1.0 + alpha[b] * dT),
                          ka[b],
                          kb[b],
                          kt[b]};
    const beam_law::Kinematics k = beam_law::kinematics(in);
    const double t = beam_law::twist_ratio(k);
    const beam_law::Out o = beam_law::forces(in, k, twist_polynomial(t));
    const bool intact = broken[b] == 0;
    outside |= static_cast<int>(intact & !twist_polynomial_applies(t));
    // Broken bonds write exact +0 (not 0 * result, which may be -0 or NaN). A bit mask rather
    // than a conditional: with a conditional, the compiler branches around the whole beam law
    // and the loop no longer vectorises.
    const std::uint64_t keep = -static_cast<std::uint64_t>(intact);
    fx[b] = masked(o.fx, keep);
    fy[b] = masked(o.fy, keep);
    fz[b] = masked(o.fz, keep);
    tix[b] = masked(o.tix, keep);
    tiy[b] = masked(o.tiy, keep);
    tiz[b] = masked(o.tiz, keep);
    tjx[b] = masked(o.tjx, keep);
    tjy[b] = masked(o.tjy, keep);
    tjz[b] = masked(o.tjz, keep);
    virial[b] = masked(o.virial, keep);
  }
  if (!outside) return;
  for (std::ptrdiff_t b = begin; b < end; ++b) {
    if (a.broken[b]) continue;
    const beam_law::In in = beam_input(a, b);
    const beam_law::Kinematics k = beam_law::kinematics(in);
    if (twist_polynomial_applies(beam_law::twist_ratio(k))) continue;
    store(a, b, beam_law::forces(in, k, beam_law::exact_twist(k)), true);
  }
}

// One copy of the loop per instruction set; the widest the CPU has is picked at run time.
__attribute__((target("arch=x86-64-v4"))) void beam_range_v4(const BeamArrays& a, std::ptrdiff_t begin,
                                                             std::ptrdiff_t end) {
  beam_range(a, begin, end);
}
__attribute__((target("arch=x86-64-v3"))) void beam_range_v3(const BeamArrays& a, std::ptrdiff_t begin,
                                                             std::ptrdiff_t end) {
  beam_range(a, begin, end);
}
void beam_range_base(const BeamArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) { beam_range(a, begin, end); }

using BeamRange = void (*)(const BeamArrays&, std::ptrdiff_t, std::ptrdiff_t);

BeamRange beam_range_for(BeamLoopIsa isa) {
  switch (isa) {
    case BeamLoopIsa::x86_64_v4: return beam_range_v4;
    case BeamLoopIsa::x86_64_v3: return beam_range_v3;
    case BeamLoopIsa::baseline: return beam_range_base;
  }
  return beam_range_base;
}

__attribute__((always_inline)) inline BeamKinematics kinematics(const ElementStore& el, const BondStore& bonds,
                                                              std::size_t b) {
  const Index i = bonds.i[b], j = bonds.j[b];
  return {el.position.get(i), el.position.get(j), el.orientation.get(i), el.orientation.get(j),
          bonds.frame0.get(b)};
}

BeamStiffness stiffness(const BondStore& bonds, std::size_t b, double dT) {
  return {bonds.l0[b] * (1.0 + bonds.alpha[b] * dT), bonds.k_axial[b], bonds.k_bend[b],
          bonds.k_twist[b]};
}

}  // namespace

bool beam_loop_isa_available(BeamLoopIsa isa) {
  switch (isa) {
    case BeamLoopIsa::x86_64_v4: return __builtin_cpu_supports("x86-64-v4");
    case BeamLoopIsa::x86_64_v3: return __builtin_cpu_supports("x86-64-v3");
    case BeamLoopIsa::baseline: return true;
  }
  return false;
}

BeamLoopIsa widest_beam_loop_isa() {
  static const BeamLoopIsa widest = beam_loop_isa_available(BeamLoopIsa::x86_64_v4)   ? BeamLoopIsa::x86_64_v4
                                    : beam_loop_isa_available(BeamLoopIsa::x86_64_v3) ? BeamLoopIsa::x86_64_v3
                                                                                      : BeamLoopIsa::baseline;
  return widest;
}

const char* beam_loop_isa_name(BeamLoopIsa isa) {
  switch (isa) {
    case BeamLoopIsa::x86_64_v4: return "x86-64-v4 (AVX-512)";
    case BeamLoopIsa::x86_64_v3: return "x86-64-v3 (AVX2)";
    case BeamLoopIsa::baseline: return "x86-64 (SSE2)";
  }
  return "?";
}

void evaluate_bonds(const ElementStore& el, BondStore& bonds, double dT, int threads, BeamLoopIsa isa) {
  if (!beam_loop_isa_available(isa))
    throw std::invalid_argument(std::string("bond loop: this CPU lacks ") + beam_loop_isa_name(isa));
  const BeamArrays a = arrays_of(el, bonds, dT);
  const BeamRange range = beam_range_for(isa);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bonds.size());
  const int team = n >= kParallelMinimum ? threads : 1;
#pragma omp parallel num_threads(team)
  {
    // The static schedule's split of [0, n) by hand, so that each thread runs one vector loop.
    const std::ptrdiff_t t = omp_get_thread_num(), nt = omp_get_num_threads();
    range(a, n * t / nt, n * (t + 1) / nt);
  }
}

void evaluate_bonds(const ElementStore& el, BondStore& bonds, double dT, int threads) {
  evaluate_bonds(el, bonds, dT, threads, widest_beam_loop_isa());
}

void gather_bond_forces(ElementStore& el, const BondStore& bonds, const Adjacency& adj,
                        double* virial_sum, int threads) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(el.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n >= kParallelMinimum)
  for (std::ptrdiff_t e = 0; e < n; ++e) {
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0, w = 0;
    for (std::uint32_t k = adj.offset[e]; k < adj.offset[e + 1]; ++k) {
      const std::uint32_t b = adj.entry[k] >> 1;
      const bool j_end = adj.entry[k] & 1u;
      const double sign = j_end ? 1.0 : -1.0;
      fx += sign * bonds.force_j.x[b];
      fy += sign * bonds.force_j.y[b];
      fz += sign * bonds.force_j.z[b];
      const Vec3Array& t = j_end ? bonds.torque_j : bonds.torque_i;
      tx += t.x[b];
      ty += t.y[b];
      tz += t.z[b];
      w += bonds.virial[b];
    }
    virial_sum[e] = w;
    el.force.x[e] = fx;
    el.force.y[e] = fy;
    el.force.z[e] = fz;
    el.torque.x[e] = tx;
    el.torque.y[e] = ty;
    el.torque.z[e] = tz;
  }
}

double bond_energy(const ElementStore& el, const BondStore& bonds, double dT) {
  double u = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (!bonds.broken[b]) u += cohesive_beam(kinematics(el, bonds, b), stiffness(bonds, b, dT)).energy;
  return u;
}

}  // namespace dem
