// The softening bonds' energy-equivalent openings (failure/softening.hpp), vectorised across the
// bonds in the law: the beam law's kinematics and energy (bonds/cohesive_beam.hpp) on each lane,
// the ends and the bond streams gathered through the list's indices. Every lane gives the bits of
// equivalent_opening() (IEEE operations in the scalar reference's order, no contraction); a bond
// whose twist lies beyond the polynomial's range is done by equivalent_opening() itself.
#include "thermodem/bonds/beam_evaluator.hpp"
#include "thermodem/core/isa.hpp"
#include "thermodem/failure/softening.hpp"

#include <algorithm>
#include <cmath>

namespace dem {
namespace {

// What the kernel reads (the staged indices, the element and bond streams) and writes.
struct OpeningArrays {
  const std::int64_t *i, *j, *b, *cls;  // per listed bond: its ends, its index, its class
  const double* offset;                 // per listed bond: its free length's dT (bond_offset())
  const double *px, *py, *pz, *qw, *qx, *qy, *qz, *radius;
  const double *f0w, *f0x, *f0y, *f0z, *l0;
  const BondClasses* classes;
  double* opening;       // per listed bond: sqrt(2 U / k_axial)
  std::uint64_t* redo;   // per listed bond: all ones where the lane's twist is not exact
};

struct OpeningKernel {
  __attribute__((always_inline)) static void run(const OpeningArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    const std::int64_t *__restrict I = a.i, *__restrict J = a.j, *__restrict B = a.b, *__restrict C = a.cls;
    const double* __restrict offset = a.offset;
    const double *__restrict px = a.px, *__restrict py = a.py, *__restrict pz = a.pz;
    const double *__restrict qw = a.qw, *__restrict qx = a.qx, *__restrict qy = a.qy, *__restrict qz = a.qz;
    const double* __restrict radius = a.radius;
    const double *__restrict f0w = a.f0w, *__restrict f0x = a.f0x, *__restrict f0y = a.f0y, *__restrict f0z = a.f0z;
    const double* __restrict L0 = a.l0;
    double* __restrict opening = a.opening;
    std::uint64_t* __restrict redo = a.redo;
    const BondClasses classes = *a.classes;
#pragma GCC ivdep
    for (std::ptrdiff_t k = begin; k < end; ++k) {
      const std::int64_t i = I[k], j = J[k], b = B[k];
      const double l0 = L0[b];
      // The stiffness as bond_constants() derives it (a series beam wherever the class is one).
      const ClassConstants c = class_constants<true>(classes, C[k], radius[i] + radius[j], l0);
      const beam_law::In in{px[j] - px[i],
                            py[j] - py[i],
                            pz[j] - pz[i],
                            {qw[i], qx[i], qy[i], qz[i]},
                            {qw[j], qx[j], qy[j], qz[j]},
                            {f0w[b], f0x[b], f0y[b], f0z[b]},
                            l0 * (1.0 + c.alpha * offset[k]),
                            c.k.k_axial,
                            c.k.k_bend,
                            c.k.k_twist};
      const beam_law::Kinematics kin = beam_law::kinematics(in);
      const double t = beam_law::twist_ratio(kin);
      // exact_twist()'s polynomial: its ratio is the same for rel and -rel.
      const double u = beam_law::energy(in, kin, kin.L - in.l0, twist_polynomial(t));
      const double positive = u < 0.0 ? 0.0 : u;  // std::max(u, 0.0)
      opening[k] = std::sqrt(2.0 * positive / c.k.k_axial);
      redo[k] = -static_cast<std::uint64_t>(!twist_polynomial_applies(t));
    }
  }
};

using Copies = IsaCopies<OpeningKernel, OpeningArrays>;

}  // namespace

void softening_openings(const ElementStore& el, const BondStore& bonds, double dT, SofteningScratch& s) {
  const std::size_t n = bonds.softening.size();
  s.i.resize(n), s.j.resize(n), s.b.resize(n), s.cls.resize(n), s.offset.resize(n), s.opening.resize(n),
      s.redo.resize(n);
  if (n == 0) return;
  if (bonds.l0.size() != bonds.size() || bonds.frame0.size() != bonds.size()) {  // no kept geometry
    for (std::size_t k = 0; k < n; ++k) s.opening[k] = equivalent_opening(el, bonds, bonds.softening[k].bond, dT);
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Index b = bonds.softening[k].bond;
    s.i[k] = bonds.i[b], s.j[k] = bonds.j[b], s.b[k] = b;
    s.cls[k] = bonds.classes.class_of(bonds.type[b], bonds.material[b]);
    s.offset[k] = bond_offset(bonds, b, dT);
  }
  const OpeningArrays a{s.i.data(),
                        s.j.data(),
                        s.b.data(),
                        s.cls.data(),
                        s.offset.data(),
                        el.position.x.data(),
                        el.position.y.data(),
                        el.position.z.data(),
                        el.orientation.w.data(),
                        el.orientation.x.data(),
                        el.orientation.y.data(),
                        el.orientation.z.data(),
                        el.radius.data(),
                        bonds.frame0.w.data(),
                        bonds.frame0.x.data(),
                        bonds.frame0.y.data(),
                        bonds.frame0.z.data(),
                        bonds.l0.data(),
                        &bonds.classes,
                        s.opening.data(),
                        s.redo.data()};
  Copies::pick(chosen_isa())(a, 0, static_cast<std::ptrdiff_t>(n));
  for (std::size_t k = 0; k < n; ++k)
    if (s.redo[k]) s.opening[k] = equivalent_opening(el, bonds, bonds.softening[k].bond, dT);
}

}  // namespace dem
