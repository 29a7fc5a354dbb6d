// The two-pass form of the bond loop (bonds/bond_loop.hpp): every bond evaluated into
// BondResults by the generic loop over the beam evaluator, then each element's bonds gathered in
// the fixed CSR order. Tests, references, and the bond pass's fallback for unsorted bonds.
#include "thermodem/bonds/pass_support.hpp"

namespace dem {

using namespace bond_pass;

void bond_pass::evaluate_all(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT,
                             ThreadTeam& team, int threads, Isa isa, std::vector<double>& record_storage) {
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

void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, int threads,
                    Isa isa) {
  std::vector<double> record_storage;
  ThreadTeam team;
  bond_pass::evaluate_all(el, bonds, out, dT, team, threads, isa, record_storage);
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

}  // namespace dem
