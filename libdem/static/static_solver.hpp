// The static solver of a bonded sample: the equilibrium an explicit stage reaches
// at zero rate, found by Newton iterations on the engine's own forces with the beams' tangent
// stiffness at bonding (beam_tangent.hpp) assembled over the free degrees of freedom.
//
// Each iteration evaluates the engine's bond pass at the current configuration (the law in
// full, broken bonds carrying nothing, the free lengths at the engine's temperature: the
// thermal load l0 alpha dT is in it) and corrects the positions and orientations by
// K0^-1 r. K0 is the exact tangent at bonding and close to it elsewhere (strains ~1e-3), so
// each iteration gains about three digits until the residual is round-off.
//
// Held degrees of freedom (an element's imposed translation components, engine.elements()
// .fixed) keep their values. The rigid-body modes they leave free are removed as a free
// explicit sample keeps them: pinned at one element during the iterations, then the motion
// since bonding is freed of its rigid part (mass- and inertia-weighted least squares).
// Deterministic: one assembly order (bond order), a sequential factorisation, one iteration
// rule; the bond pass has the same bits on any thread count. THERMODEM_STATIC_DEBUG set: each
// solver's set-up and each iteration's residual go to stderr.
#pragma once

#include "thermodem/engine/engine.hpp"

#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <vector>

namespace dem {

// How each iteration's correction is found. The first four solve K0 u = r (the Anderson-
// accelerated iteration below): CHOLMOD's supernodal or simplicial Cholesky factorisation (once
// per solver), or Eigen's conjugate gradients with an incomplete Cholesky or a block-Jacobi (each
// element's 6 x 6 block) preconditioner. tangent_cg: Newton's method, CG on the tangent of the
// engine's forces, matrix-free (tangent_krylov.hpp), preconditioned by a two-level smoothed
// aggregation of K0 (aggregation.hpp).
enum class LinearMethod : std::uint8_t { cholmod_supernodal = 0, cholmod_simplicial = 1, cg_incomplete_cholesky = 2,
                                         cg_block_jacobi = 3, tangent_cg = 4 };
inline constexpr int kLinearMethods = 5;
inline constexpr const char* kLinearMethodNames[kLinearMethods] = {
    "cholmod_supernodal", "cholmod_simplicial", "cg_incomplete_cholesky", "cg_block_jacobi", "tangent_cg"};

// The runners' method: THERMODEM_STATIC_SOLVER (a name above) when set, else tangent_cg
// (the fastest measured: BENCHMARKS.md, "The static solver"). Throws std::invalid_argument
// for another name.
LinearMethod default_linear_method();

// Per element, the degrees of freedom a solve holds: bits 0-2 translation x, y, z (DofMask),
// bits 3-5 rotation about x, y, z.
inline constexpr std::uint8_t kHoldRotX = 8, kHoldRotY = 16, kHoldRotZ = 32, kHoldAll = 63;

struct StaticReport {
  int iterations = 0;           // Newton iterations
  double residual_start = 0;    // largest free generalised force before [N, N m / m]
  double residual_end = 0;      // and after
  std::size_t inner_iterations = 0;  // CG iterations summed (0 for CHOLMOD)
};

class StaticSolver {
 public:
  // K0 of `engine`'s intact bonds over the degrees of freedom `held` (per element, the bits
  // above) leaves free; empty `held`: the engine's imposed components. Pins the rigid modes
  // left free when `remove_rigid_modes`, then factorises (CHOLMOD) or sets up the
  // preconditioner. Throws std::runtime_error when the factorisation fails (a sample in pieces).
  // `all_bonds`: K0 of every bond, broken or not (the sample as bonded: the same solver whatever
  // has broken since), and no piece held at set-up; hold_fragments() then holds the loose ones.
  StaticSolver(const Engine& engine, LinearMethod method = LinearMethod::cholmod_supernodal,
               std::vector<std::uint8_t> held = {}, bool remove_rigid_modes = true, bool all_bonds = false);
  ~StaticSolver();
  StaticSolver(const StaticSolver&) = delete;
  StaticSolver& operator=(const StaticSolver&) = delete;

  // Brings `engine` to equilibrium at its temperature, held degrees of freedom kept; zero
  // velocities; removes the free rigid motion; refreshes the forces.
  StaticReport equilibrate(Engine& engine) const;

  // The linear solve K0 u = f over the free degrees of freedom (free_index()); throws
  // std::logic_error for tangent_cg (which solves with the tangent, in equilibrate()).
  Eigen::VectorXd solve(const Eigen::VectorXd& f) const;
  // Holds the elements outside the largest piece of `engine`'s intact bonds where they are (a
  // function of the broken set alone): equilibrate() leaves them, their forces out of its
  // residual, as a solver set up now would hold them; its preconditioner stays as set up
  // (restricted to the other elements, still positive definite).
  void hold_fragments(const Engine& engine);
  // Whether element e is held by hold_fragments() (its free degrees of freedom neither move nor count).
  bool loose(std::size_t e) const { return !loose_.empty() && loose_[e]; }
  // Degree of freedom d (0-5) of element e among the free ones, or -1 when held.
  std::int64_t free_index(std::size_t e, int d) const { return index_[6 * e + static_cast<std::size_t>(d)]; }
  std::size_t free_count() const { return free_; }
  // K0's lower triangle over the free degrees of freedom.
  const Eigen::SparseMatrix<double>& stiffness() const { return K_; }
  std::size_t inner_iterations() const { return inner_; }

  // Bytes held (matrix and factor, as CHOLMOD or the preconditioner reports them).
  std::size_t memory_bytes() const;

 private:
  struct Linear;
  void factorise(const Engine& engine);  // of K_ by method_ (CHOLMOD), or the preconditioner's set-up (CG)
  void remove_rigid_motion(Engine& engine) const;
  LinearMethod method_;
  bool all_bonds_ = false;
  std::vector<std::uint8_t> held_;   // as given (without the pins)
  std::vector<bool> loose_;          // hold_fragments()'s (empty: none)
  std::vector<std::int64_t> index_;  // 6 per element
  std::size_t free_ = 0;
  Eigen::SparseMatrix<double> K_;
  std::unique_ptr<Linear> linear_;
  // The rigid modes left free: coefficients over (t_x, t_y, t_z, w_x, w_y, w_z) about centre_.
  Eigen::MatrixXd modes_;
  Vec3 centre_ = Vec3::Zero();
  double scale_ = 1;  // length scale of the rotation modes [m]
  // The free forces' floor of round-off [N]: the largest translational stiffness of K0's
  // diagonal times eight ulps of the largest coordinate (a residual from the positions'
  // round-off alone, which no displacement can lower).
  double force_noise_ = 0;
  mutable std::size_t inner_ = 0;
};

// The six rigid modes at the reference position x (about `centre`, rotations scaled by 1 /
// `scale` so both kinds are lengths), restricted to an element there: its 6 generalised
// displacements (rows) x the 6 modes.
Eigen::Matrix<double, 6, 6> rigid_modes_at(const Vec3& x, const Vec3& centre, double scale);

// The equivalent nodal load of the bonds' thermal elongation at dT (each bond's own under a
// temperature field, bond_offset()): each intact bond pushes its ends apart along its chord at
// bonding by k_axial l0 alpha dT (the force the beam carries with its ends at their bonded places). Over the free degrees of freedom of `solver`.
Eigen::VectorXd thermal_load(const Engine& engine, const StaticSolver& solver, double dT);

}  // namespace dem
