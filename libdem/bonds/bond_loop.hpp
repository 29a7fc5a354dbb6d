// The loop over bonds, written once: evaluate every beam into the per-bond buffers, then
// let each element gather its bonds in the fixed CSR order (DESIGN §5). The result does not
// depend on the thread count.
#pragma once

#include "thermodem/bonds/cohesive_beam.hpp"
#include "thermodem/core/bond_store.hpp"
#include "thermodem/core/element_store.hpp"
#include "thermodem/core/isa.hpp"
#include "thermodem/core/material.hpp"
#include "thermodem/core/thread_team.hpp"

#include <vector>

namespace dem {

// The class table of materials[0] (matrix) and materials[1] (inclusion, if given), with
// interface bonds as matrix beams or (series_interfaces) as series beams.
BondClasses bond_classes(const std::vector<Material>& materials, bool series_interfaces);

// A bond's constants, as the bond loop derives them: the initial chord's length and the triad
// at bonding from the ends' reference positions, the stiffness from the class and the radii.
struct BondConstants {
  double l0 = 0;       // free length at the reference temperature [m]
  double alpha = 0;    // free-length expansion coefficient [1/K]
  double k_axial = 0;  // E S / l0 [N/m]
  double k_bend = 0;   // E I / l0 [N m]
  double k_twist = 0;  // G J / l0 [N m]
  Quat frame0 = Quat::Identity();  // lab axes -> beam triad at bonding
};
BondConstants bond_constants(const ElementStore& el, const BondStore& bonds, std::size_t b);
// bond_constants() with the length and the triad at bonding read from what derive_bond_geometry()
// keeps (bonds.l0, bonds.frame0: bond_constants()' own bits), where it was called; derived
// again (a square root and a rotation between two vectors) where it was not.
BondConstants kept_bond_constants(const ElementStore& el, const BondStore& bonds, std::size_t b);
// Fills bonds.frame0 and bonds.l0 (the triads and lengths at bonding the bond loop reads) with
// bond_constants()'s (needs bonds.classes); the loop refuses bonds without them.
void derive_bond_geometry(const ElementStore& el, BondStore& bonds);

// Evaluates all bonds at temperature offset dT = T - T0 (free lengths l0 (1 + alpha dT),
// eq. 16-17) into `out` (resized to the bond count), vectorised across bonds. Broken bonds
// write zeros. Here and in every function below that takes dT, a bond store with a temperature
// field (BondGeometry::free_dT not empty) gives each bond its own dT instead (bond_offset()). Parallel over bonds (on a team of its own: tests and references).
void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, int threads);
// The same with a given instruction set (core/isa.hpp; for tests and benchmarks); throws if the CPU lacks it.
void evaluate_bonds(const ElementStore& el, const BondStore& bonds, BondResults& out, double dT, int threads,
                    Isa isa);

// One bond's scalar result as an undamaged beam (cohesive_beam(), exact twist), broken or not: the
// reference every lane of the loop matches, and the softening law's undamaged energy.
BeamResult reference_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT);
// The same with the bond's constants given (kept_bond_constants()'s or bond_constants()').
BeamResult reference_result(const ElementStore& el, const BondStore& bonds, std::size_t b, const BondConstants& k,
                            double dT);

// One bond's results at dT, one at a time, with the bits the bond loop gives it (zeros when
// broken, the undamaged beam's times 1 - d when softening, energy included): for the few bonds
// whose force is needed after a pass (the failure check, probes).
BeamResult bond_result(const ElementStore& el, const BondStore& bonds, std::size_t b, double dT);

// Sums each element's bond forces and torques into el.force / el.torque, and its bonds'
// virials r_ij . f_ij into virial_sum[e] (3 Omega_i times its hydrostatic stress, eq. 13-14).
// Parallel over elements.
void gather_bond_forces(ElementStore& el, const BondResults& results, const Adjacency& adj, double* virial_sum,
                        ThreadTeam& team, int threads);
// The same on a team of its own (tests and references).
void gather_bond_forces(ElementStore& el, const BondResults& results, const Adjacency& adj, double* virial_sum,
                        int threads);

// evaluate_bonds() and then gather_bond_forces(), with the same bits, in one pass over blocks of
// elements and without per-bond arrays: each block's bonds (those whose i end is in the block)
// are evaluated into a per-thread scratch that stays in cache, and each result is at once added
// to its j end's sums (in bond order, so the sums are gather_bond_forces()'s) and continued
// into its i end's. The few elements with a bond evaluated in another member's range have their
// bonds' results set aside and are summed once every range is done, in the same order. The plan of that split
// (which elements, where each result goes) and the scratch are built on the first pass and
// again when the team size changes. The beam loop reads the elements through one 64-byte record
// each (position, orientation, radius), packed at the start of the pass, and the j ends' sums go
// to one 64-byte row each, so that a far end costs one cache line to read and one to add into.
// Falls back to the two passes where the bonds are not sorted by their i end.
class BondPass {
 public:
  // On `threads` members of `team` (the engine's).
  void evaluate_and_gather(ElementStore& el, const BondStore& bonds, const Adjacency& adj, double* virial_sum,
                           double dT, ThreadTeam& team, int threads);
  // Bytes held (plan, scratch, set-aside results).
  std::size_t memory_bytes() const;

 private:
  struct Pass;
  void plan(const BondStore& bonds, const Adjacency& adj, std::size_t elements, int team);
  void gather_range(const Pass& p, std::size_t c, int member);
  void sum_late(const Pass& p, std::size_t c);

  int team_ = 0;  // the plan's team size; 0: no plan yet
  std::size_t elements_ = 0, bond_count_ = 0;
  std::vector<std::uint8_t> late_;               // per element: 1 if its sums wait for every range
  std::vector<Index> late_elements_;             // those elements, ascending
  std::vector<std::uint32_t> late_offset_;       // each late element's first entry in consume_slot_
  std::vector<std::size_t> late_begin_;          // per range: its first late element (team + 1)
  std::vector<std::uint32_t> consume_slot_;      // per late element, its bonds' slots in CSR order
  std::vector<std::size_t> production_begin_;    // per range: the first slot of its run
  std::vector<double> set_aside_;                // 7 values per slot: f_j, the end's torque, virial
  std::size_t scratch_stride_ = 0;               // bonds per component of a member's scratch
  std::vector<std::vector<double>> scratch_;     // per member: 10 components of scratch_stride_
  std::vector<double> record_storage_;           // the elements' records the beam loop reads
  // The elements' sum rows the pass adds into. Every row is zero between passes: zero when
  // allocated, and an element's row is zeroed again at its turn, once read (a late element's is
  // never written). So the pass needs no zeroing sweep of its own.
  std::vector<double> sum_storage_;
  BondResults fallback_;                         // the two passes' buffers (unsorted bonds only)
};

// Total elastic energy of the intact bonds at dT [J] (a softening bond's times 1 - d), summed in
// bond order.
double bond_energy(const ElementStore& el, const BondStore& bonds, double dT);

}  // namespace dem
