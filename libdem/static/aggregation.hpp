// The coarse level of a two-level smoothed-aggregation preconditioner for the beam network
// (Vanek, Mandel and Brezina 1996): the elements grouped by cells of the box (about
// kPerAggregate each), each group's six rigid-body modes its coarse degrees of freedom
// (orthonormalised over its free degrees of freedom), the tentative prolongator smoothed by one
// damped block-Jacobi step of K0, the coarse matrix P^T K0 P factorised by CHOLMOD. The smoother
// is the element block-Jacobi (tangent_krylov.hpp), damped by 4 / (3 rho(D^-1 K0)).
#pragma once

#include "thermodem/engine/engine.hpp"

#include <Eigen/SparseCore>
#include <memory>

namespace dem {

class StaticSolver;
class ElementBlockJacobi;

class SmoothedAggregation {
 public:
  static constexpr double kPerAggregate = 64;
  // K_lower: K0's lower triangle over `solver`'s free degrees of freedom. Throws
  // std::runtime_error when the coarse matrix cannot be factorised.
  SmoothedAggregation(const Engine& engine, const StaticSolver& solver, const Eigen::SparseMatrix<double>& K_lower,
                      const ElementBlockJacobi& smoother);
  ~SmoothedAggregation();
  // P Ac^-1 P^T r.
  Eigen::VectorXd coarse_correction(const Eigen::VectorXd& r) const;
  // The smoother's damping weight.
  double weight() const { return weight_; }
  std::size_t coarse_size() const;
  std::size_t memory_bytes() const;

 private:
  struct Coarse;
  Eigen::SparseMatrix<double> P_;
  std::unique_ptr<Coarse> coarse_;
  double weight_ = 1;
};

}  // namespace dem
