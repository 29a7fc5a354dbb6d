#include "thermodem/static/aggregation.hpp"

#include "thermodem/static/static_solver.hpp"
#include "thermodem/static/tangent_krylov.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace dem {

using SpMat = Eigen::SparseMatrix<double>;

struct SmoothedAggregation::Coarse {
  Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> llt;
};

namespace {

// The elements of each aggregate (ascending): the cells of an m x m x m grid over the reference
// positions' bounding box, m^3 about n / per, in cell order, empty cells skipped.
std::vector<std::vector<std::size_t>> aggregates(const ElementStore& el, double per) {
  const std::size_t n = el.size();
  const int m = std::max(1, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n) / per))));
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t e = 0; e < n; ++e) {
    lo = lo.cwiseMin(el.reference_position.get(e));
    hi = hi.cwiseMax(el.reference_position.get(e));
  }
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(m) * m * m);
  for (std::size_t e = 0; e < n; ++e) {
    const Vec3 s = (el.reference_position.get(e) - lo).cwiseQuotient(extent) * m;
    std::size_t c = 0;
    for (int a = 2; a >= 0; --a) c = c * m + static_cast<std::size_t>(std::clamp(static_cast<int>(s[a]), 0, m - 1));
    cells[c].push_back(e);
  }
  cells.erase(std::remove_if(cells.begin(), cells.end(), [](const auto& c) { return c.empty(); }), cells.end());
  return cells;
}

// The tentative prolongator: per aggregate, an orthonormal basis of its rigid modes (about its
// centroid, rotations scaled by its size) over its free degrees of freedom.
SpMat tentative(const ElementStore& el, const StaticSolver& solver, const std::vector<std::vector<std::size_t>>& groups) {
  std::vector<Eigen::Triplet<double>> t;
  Eigen::Index col = 0;
  for (const auto& g : groups) {
    Vec3 centre = Vec3::Zero();
    for (const std::size_t e : g) centre += el.reference_position.get(e);
    centre /= static_cast<double>(g.size());
    double size = 0;
    for (const std::size_t e : g) size = std::max(size, (el.reference_position.get(e) - centre).norm());
    size = std::max(size, el.radius[g.front()]);
    std::vector<std::int64_t> rows;
    for (const std::size_t e : g)
      for (int d = 0; d < 6; ++d)
        if (solver.free_index(e, d) >= 0) rows.push_back(solver.free_index(e, d));
    if (rows.empty()) continue;
    Eigen::MatrixXd B(static_cast<Eigen::Index>(rows.size()), 6);
    Eigen::Index r = 0;
    for (const std::size_t e : g) {
      const Eigen::Matrix<double, 6, 6> M = rigid_modes_at(el.reference_position.get(e), centre, size);
      for (int d = 0; d < 6; ++d)
        if (solver.free_index(e, d) >= 0) B.row(r++) = M.row(d);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(B.rows(), 6);
    qr.setThreshold(1e-10);
    qr.compute(B);
    const Eigen::Index rank = qr.rank();
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(B.rows(), rank);
    for (Eigen::Index k = 0; k < rank; ++k)
      for (Eigen::Index i = 0; i < B.rows(); ++i) t.emplace_back(static_cast<Eigen::Index>(rows[static_cast<std::size_t>(i)]), col + k, Q(i, k));
    col += rank;
  }
  SpMat P(static_cast<Eigen::Index>(solver.free_count()), col);
  P.setFromTriplets(t.begin(), t.end());
  return P;
}

// The spectral radius of D^-1 K by power iterations (an estimate from below: 5 % added), K
// given by its lower triangle L.
double spectral_radius(const SpMat& Dinv, const SpMat& L) {
  Eigen::VectorXd v(L.rows());
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = 1.0 + 0.5 * std::sin(1.3 * static_cast<double>(k));
  double rho = 0;
  for (int it = 0; it < 30; ++it) {
    const Eigen::VectorXd Kv = L.selfadjointView<Eigen::Lower>() * v;
    const Eigen::VectorXd w = Dinv * Kv;
    rho = w.norm() / v.norm();
    v = w / w.norm();
  }
  return 1.05 * rho;
}

// K X for the symmetric K given by its lower triangle L (diagonal d): L X + (X^T L)^T - d X,
// without forming K (twice L's memory) nor K X's whole product at once.
SpMat symmetric_times(const SpMat& L, const Eigen::VectorXd& d, const SpMat& X) {
  const SpMat lower = L * X;
  const SpMat Xt = X.transpose();
  const SpMat upper = SpMat(Xt * L).transpose();
  return lower + upper - SpMat(d.asDiagonal() * X);
}

// Appends the columns of B (in order) to A, whose next column is `col`.
void append_columns(SpMat& A, Eigen::Index& col, const SpMat& B) {
  for (Eigen::Index c = 0; c < B.cols(); ++c, ++col) {
    A.startVec(col);
    for (SpMat::InnerIterator it(B, c); it; ++it) A.insertBack(it.row(), col) = it.value();
  }
}

// f(first column, the block of X's columns) over blocks of kBlock columns of X, in order.
constexpr Eigen::Index kBlock = 384;
template <class F>
void for_each_column_block(const SpMat& X, F&& f) {
  for (Eigen::Index c0 = 0; c0 < X.cols(); c0 += kBlock) f(SpMat(X.middleCols(c0, std::min(kBlock, X.cols() - c0))));
}

}  // namespace

SmoothedAggregation::SmoothedAggregation(const Engine& engine, const StaticSolver& solver, const SpMat& K_lower,
                                         const ElementBlockJacobi& smoother)
    : coarse_(std::make_unique<Coarse>()) {
  // P = T - w D^-1 K T and Ac = P^T K P, a block of columns at a time (the set-up's memory is
  // then L, P and one block's products, not the full K and K P).
  const SpMat Dinv = smoother.as_matrix();
  const double rho = spectral_radius(Dinv, K_lower);
  weight_ = 4.0 / (3.0 * rho);
  const Eigen::VectorXd d = K_lower.diagonal();
  const SpMat T = tentative(engine.elements(), solver, aggregates(engine.elements(), kPerAggregate));
  P_.resize(T.rows(), T.cols());
  Eigen::Index col = 0;
  for_each_column_block(T, [&](const SpMat& Tb) {
    append_columns(P_, col, SpMat(Tb - weight_ * (Dinv * symmetric_times(K_lower, d, Tb))));
  });
  P_.finalize();
  const SpMat Pt = P_.transpose();
  SpMat Ac(P_.cols(), P_.cols());
  col = 0;
  for_each_column_block(P_, [&](const SpMat& Pb) { append_columns(Ac, col, SpMat(Pt * symmetric_times(K_lower, d, Pb))); });
  Ac.finalize();
  coarse_->llt.compute(Ac);
  if (coarse_->llt.info() != Eigen::Success)
    throw std::runtime_error("static solver: the coarse matrix of the aggregation preconditioner is singular");
}

SmoothedAggregation::~SmoothedAggregation() = default;

Eigen::VectorXd SmoothedAggregation::coarse_correction(const Eigen::VectorXd& r) const {
  // Column by column (P^T r as a row-major product would go to Eigen's OpenMP threads).
  Eigen::VectorXd rc(P_.cols());
  for (Eigen::Index c = 0; c < P_.cols(); ++c) {
    double s = 0;
    for (SpMat::InnerIterator it(P_, c); it; ++it) s += it.value() * r[it.row()];
    rc[c] = s;
  }
  return P_ * coarse_->llt.solve(rc);
}

std::size_t SmoothedAggregation::coarse_size() const { return static_cast<std::size_t>(P_.cols()); }

std::size_t SmoothedAggregation::memory_bytes() const {
  return static_cast<std::size_t>(P_.nonZeros()) * (sizeof(double) + sizeof(int)) + coarse_->llt.cholmod().memory_usage;
}

}  // namespace dem
