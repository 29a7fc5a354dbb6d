// The cohesive beam as the bond loop's evaluator (bonds/bond_evaluation.hpp; internal to
// libdem/bonds): what a bond reads of its ends (a record: position, orientation, radius), its
// per-bond streams (class, length and triad at bonding), the law on one lane with the twist
// polynomial, and the scalar reference for the rare bonds beyond the polynomial's range.
#pragma once

#include "thermodem/bonds/bond_evaluation.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/bonds/cohesive_beam.hpp"
#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"

#include <cstdint>

namespace dem {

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
__attribute__((always_inline)) inline ClassConstants class_constants(const BondClasses& c, std::int64_t cls,
                                                                     double radius_sum, double l0) {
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

struct BeamEvaluator {
  // An element's record: what the beam reads of it.
  enum Record : std::ptrdiff_t { kPx, kPy, kPz, kQw, kQx, kQy, kQz, kRadius };

  struct Params {
    const std::uint8_t *type, *material;  // the class, with the table
    const double* l0;                     // lengths at bonding
    const double *f0w, *f0x, *f0y, *f0z;  // triads at bonding
    const BondClasses* classes;
    double dT;               // the uniform offset, where free_dT is null
    const double* free_dT;   // per bond under a temperature field (BondGeometry::free_dT), or null
    const ElementStore* el;  // for the scalar reference
    const BondStore* bonds;
  };
  static Params params(const ElementStore& el, const BondStore& b, double dT) {
    return {b.type.data(), b.material.data(), b.l0.data(), b.frame0.w.data(), b.frame0.x.data(),
            b.frame0.y.data(), b.frame0.z.data(), &b.classes, dT,
            b.free_dT.empty() ? nullptr : b.free_dT.data(), &el, &b};
  }

  // Elements [begin, end) into their records.
  static void pack(const ElementStore& el, double* __restrict rec, std::ptrdiff_t begin, std::ptrdiff_t end) {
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

  // Staged per bond: its class.
  __attribute__((always_inline)) static std::int64_t stage(const Params& p, std::ptrdiff_t b) {
    return p.classes->class_of(p.type[b], p.material[b]);
  }

  // The triads' and lengths' streams, and the class flags: without these prefetches the triads'
  // loads held about a quarter of the loop's profile samples at 100k elements.
  __attribute__((always_inline)) static void prefetch(const Params& p, std::ptrdiff_t begin, std::ptrdiff_t end) {
    for (std::ptrdiff_t b = begin; b < end; b += kCacheLine / sizeof(double))
      for (const double* v : {p.f0w, p.f0x, p.f0y, p.f0z, p.l0}) __builtin_prefetch(v + b);
    if (p.free_dT)
      for (std::ptrdiff_t b = begin; b < end; b += kCacheLine / sizeof(double)) __builtin_prefetch(p.free_dT + b);
    for (std::ptrdiff_t b = begin; b < end; b += kCacheLine)
      for (const std::uint8_t* v : {p.type, p.material}) __builtin_prefetch(v + b);
  }

  // No series beam in the pass: the lanes without the second half-beam serve.
  static bool fast(const Params& p) { return p.classes->interface_offset == 0; }
  // A temperature field: the lanes that read each bond's offset serve.
  static bool field(const Params& p) { return p.free_dT != nullptr; }

  // The law on one lane (Fast: no series beam; Field: each bond's own dT, free_dT[b], else the
  // one uniform dT, so the uniform pass reads no extra stream and keeps its code).
  template <bool Fast, bool Field = false>
  struct Lanes {
    const double *__restrict L0, *__restrict f0w, *__restrict f0x, *__restrict f0y, *__restrict f0z;
    const double* __restrict free_dT;
    BondClasses classes;
    double dT;
    explicit Lanes(const Params& p)
        : L0(p.l0), f0w(p.f0w), f0x(p.f0x), f0y(p.f0y), f0z(p.f0z), free_dT(p.free_dT), classes(*p.classes),
          dT(p.dT) {}

    __attribute__((always_inline)) BondOut operator()(const double* __restrict rec, std::int64_t i, std::int64_t j,
                                                      std::ptrdiff_t b, std::int64_t cls) const {
      const double l0 = L0[b];
      double offset;
      if constexpr (Field)
        offset = free_dT[b];
      else
        offset = dT;
      const ClassConstants k = class_constants<!Fast>(classes, cls, rec[i + kRadius] + rec[j + kRadius], l0);
      const beam_law::In in{rec[j + kPx] - rec[i + kPx],
                            rec[j + kPy] - rec[i + kPy],
                            rec[j + kPz] - rec[i + kPz],
                            {rec[i + kQw], rec[i + kQx], rec[i + kQy], rec[i + kQz]},
                            {rec[j + kQw], rec[j + kQx], rec[j + kQy], rec[j + kQz]},
                            {f0w[b], f0x[b], f0y[b], f0z[b]},
                            l0 * (1.0 + k.alpha * offset),
                            k.k.k_axial,
                            k.k.k_bend,
                            k.k.k_twist};
      const beam_law::Kinematics kin = beam_law::kinematics(in);
      const double t = beam_law::twist_ratio(kin);
      const beam_law::Out o = beam_law::forces(in, kin, twist_polynomial(t));
      return {o.fx, o.fy, o.fz, o.tix, o.tiy, o.tiz, o.tjx, o.tjy, o.tjz, o.virial, twist_polynomial_applies(t)};
    }
  };

  // Intact bond b beyond the polynomial's range (a twist of more than 5.7 degrees: rare in an
  // intact sample, common near cracks), by the scalar reference.
  static void fix_up(const Params& p, const ResultPointers& out, std::ptrdiff_t base, std::ptrdiff_t b) {
    const BeamResult r = reference_result(*p.el, *p.bonds, static_cast<std::size_t>(b), p.dT);
    const std::ptrdiff_t o = b - base;
    out.fx[o] = r.force_j.x(), out.fy[o] = r.force_j.y(), out.fz[o] = r.force_j.z();
    out.tix[o] = r.torque_i.x(), out.tiy[o] = r.torque_i.y(), out.tiz[o] = r.torque_i.z();
    out.tjx[o] = r.torque_j.x(), out.tjy[o] = r.torque_j.y(), out.tjz[o] = r.torque_j.z();
    out.virial[o] = r.virial;
  }
};

}  // namespace dem
