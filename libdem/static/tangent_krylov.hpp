// The Newton step of a static equilibrium without an assembled matrix: conjugate gradients on
// the tangent of the engine's own forces at the current configuration, each product one bond
// pass (a forward difference along the direction), preconditioned by the inverses of each
// element's 6 x 6 block of K0 (the beams' stiffness at bonding) and a coarse level
// (aggregation.hpp). The tangent holds what K0 lacks (the prestress's geometric stiffness), so
// Newton gains the inner tolerance per step; a bond pass costs a fraction of a sparse product
// with K0.
#pragma once

#include "thermodem/engine/engine.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

namespace dem {

class StaticSolver;
class SmoothedAggregation;

// The free generalised forces (force, torque) of the engine's last evaluation, over `solver`'s
// free degrees of freedom (0 at the elements it holds loose: StaticSolver::hold_fragments()).
Eigen::VectorXd free_forces(const Engine& engine, const StaticSolver& solver);

// Moves the free degrees of freedom by du: translations added, orientations turned by the
// rotation vector (rotate_by); the loose elements' entries are ignored. With free_forces() so
// masked, CG with a preconditioner M is CG on the other elements with their restriction of M.
void displace(Engine& engine, const StaticSolver& solver, const Eigen::VectorXd& du);

// Per element, the inverse of its block of K0 over its free degrees of freedom (identity rows
// for the held ones), applied block by block.
class ElementBlockJacobi {
 public:
  using Block = Eigen::Matrix<double, 6, 6>;
  // `diagonal`: K0's 6 x 6 diagonal blocks, one per element.
  ElementBlockJacobi(const std::vector<Block>& diagonal, const StaticSolver& solver);
  Eigen::VectorXd apply(const Eigen::VectorXd& r) const;
  // The same as a sparse matrix over the free degrees of freedom.
  Eigen::SparseMatrix<double> as_matrix() const;
  std::size_t memory_bytes() const { return inverse_.size() * sizeof(Block); }

 private:
  const StaticSolver& solver_;
  std::vector<Block> inverse_;
};

// Solves Kt du = r, Kt the tangent of the engine's forces at its configuration now, by
// preconditioned CG from du = 0 to a relative residual `tolerance`; the engine's positions and
// orientations are left bit for bit as they were (its forces are not: refresh them). The
// preconditioner: the block-Jacobi `smoother` alone, or with `coarse` the additive two-level
// w D^-1 + P Ac^-1 P^T (one bond pass per CG iteration; the symmetric multiplicative cycle
// needs three and took 13 iterations against 22 at 10,000 elements: slower). Returns the CG
// iterations.
int tangent_solve(Engine& engine, const StaticSolver& solver, const ElementBlockJacobi& smoother,
                  const SmoothedAggregation* coarse, const Eigen::VectorXd& r, double tolerance, Eigen::VectorXd& du);

}  // namespace dem
