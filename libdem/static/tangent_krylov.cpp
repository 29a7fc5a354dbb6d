#include "thermodem/static/tangent_krylov.hpp"

#include "thermodem/integrator/integrator.hpp"
#include "thermodem/static/aggregation.hpp"
#include "thermodem/static/static_solver.hpp"

#include <algorithm>
#include <cmath>

namespace dem {

Eigen::VectorXd free_forces(const Engine& engine, const StaticSolver& solver) {
  const ElementStore& el = engine.elements();
  Eigen::VectorXd r(static_cast<Eigen::Index>(solver.free_count()));
  for (std::size_t e = 0; e < el.size(); ++e) {
    const bool loose = solver.loose(e);  // held by hold_fragments(): no force of the solve's
    const Vec3 f = loose ? Vec3::Zero() : el.force.get(e), t = loose ? Vec3::Zero() : el.torque.get(e);
    for (int d = 0; d < 6; ++d)
      if (const std::int64_t k = solver.free_index(e, d); k >= 0) r[k] = d < 3 ? f[d] : t[d - 3];
  }
  return r;
}

void displace(Engine& engine, const StaticSolver& solver, const Eigen::VectorXd& du) {
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    if (solver.loose(e)) continue;
    Vec3 u = el.position.get(e), th = Vec3::Zero();
    bool turned = false;
    for (int d = 0; d < 6; ++d)
      if (const std::int64_t k = solver.free_index(e, d); k >= 0) {
        if (d < 3) u[d] += du[k];
        else th[d - 3] = du[k], turned = true;
      }
    el.position.set(e, u);
    if (turned) el.orientation.set(e, rotate_by(el.orientation.get(e), th));
  }
}

ElementBlockJacobi::ElementBlockJacobi(const std::vector<Block>& diagonal, const StaticSolver& solver)
    : solver_(solver), inverse_(diagonal.size()) {
  for (std::size_t e = 0; e < diagonal.size(); ++e) {
    Block B = diagonal[e];
    for (int d = 0; d < 6; ++d)
      if (solver.free_index(e, d) < 0) {
        B.row(d).setZero();
        B.col(d).setZero();
        B(d, d) = 1;
      }
    inverse_[e] = B.inverse();
  }
}

Eigen::VectorXd ElementBlockJacobi::apply(const Eigen::VectorXd& r) const {
  Eigen::VectorXd z(r.size());
  for (std::size_t e = 0; e < inverse_.size(); ++e) {
    Eigen::Matrix<double, 6, 1> re;
    for (int d = 0; d < 6; ++d) {
      const std::int64_t k = solver_.free_index(e, d);
      re[d] = k >= 0 ? r[k] : 0.0;
    }
    const Eigen::Matrix<double, 6, 1> ze = inverse_[e] * re;
    for (int d = 0; d < 6; ++d)
      if (const std::int64_t k = solver_.free_index(e, d); k >= 0) z[k] = ze[d];
  }
  return z;
}

Eigen::SparseMatrix<double> ElementBlockJacobi::as_matrix() const {
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t e = 0; e < inverse_.size(); ++e)
    for (int c = 0; c < 6; ++c)
      if (const std::int64_t kc = solver_.free_index(e, c); kc >= 0)
        for (int r = 0; r < 6; ++r)
          if (const std::int64_t kr = solver_.free_index(e, r); kr >= 0) t.emplace_back(kr, kc, inverse_[e](r, c));
  const auto n = static_cast<Eigen::Index>(solver_.free_count());
  Eigen::SparseMatrix<double> D(n, n);
  D.setFromTriplets(t.begin(), t.end());
  return D;
}

namespace {

// Kt v = -(F(x + h v) - F(x)) / h, the difference of two bond passes, the state restored after
// each. h makes the largest displacement of h v (a rotation counted by its arc at `length`)
// kRelativeStep of `length`: above the positions' round-off (1e-16 of the sample) by 1e-4 of
// the bond length, and small enough that the law's curvature (relative O(h v / length)) stays
// at the same level.
class TangentProduct {
 public:
  static constexpr double kRelativeStep = 1e-7;
  TangentProduct(Engine& engine, const StaticSolver& solver, const Eigen::VectorXd& r0, double length)
      : engine_(engine), solver_(solver), r0_(r0), length_(length) {
    position_ = engine.elements().position;
    orientation_ = engine.elements().orientation;
  }
  Eigen::VectorXd operator()(const Eigen::VectorXd& v) {
    double largest = 0;
    const std::size_t n = engine_.elements().size();
    for (std::size_t e = 0; e < n; ++e)
      for (int d = 0; d < 6; ++d)
        if (const std::int64_t k = solver_.free_index(e, d); k >= 0 && !solver_.loose(e))
          largest = std::max(largest, std::fabs(v[k]) * (d < 3 ? 1.0 : length_));
    if (!(largest > 0)) return Eigen::VectorXd::Zero(v.size());
    const double h = kRelativeStep * length_ / largest;
    displace(engine_, solver_, h * v);
    engine_.refresh_forces();
    Eigen::VectorXd out = (r0_ - free_forces(engine_, solver_)) / h;
    ElementStore& el = engine_.mutable_elements();
    el.position = position_;
    el.orientation = orientation_;
    return out;
  }

 private:
  Engine& engine_;
  const StaticSolver& solver_;
  const Eigen::VectorXd& r0_;
  double length_;
  Vec3Array position_;
  QuatArray orientation_;
};

// A typical bond length: twice the mean radius.
double bond_length_scale(const Engine& engine) {
  const auto& radius = engine.elements().radius;
  double sum = 0;
  for (const double r : radius) sum += r;
  return radius.empty() ? 1.0 : 2.0 * sum / static_cast<double>(radius.size());
}

}  // namespace

int tangent_solve(Engine& engine, const StaticSolver& solver, const ElementBlockJacobi& smoother,
                  const SmoothedAggregation* coarse, const Eigen::VectorXd& r, double tolerance, Eigen::VectorXd& du) {
  TangentProduct A(engine, solver, r, bond_length_scale(engine));
  const auto precondition = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    if (!coarse) return smoother.apply(q);
    return coarse->weight() * smoother.apply(q) + coarse->coarse_correction(q);
  };
  du = Eigen::VectorXd::Zero(r.size());
  const double goal = tolerance * r.norm();
  if (!(goal > 0)) return 0;
  const int max_iterations = static_cast<int>(std::max<Eigen::Index>(r.size(), 1000));
  Eigen::VectorXd res = r, z = precondition(res), p = z;
  double rz = res.dot(z);
  int it = 0;
  while (it < max_iterations && res.norm() > goal) {
    const Eigen::VectorXd Ap = A(p);
    const double pAp = p.dot(Ap);
    if (!(pAp > 0)) break;  // not positive along p: the step so far is the best CG has
    const double a = rz / pAp;
    du += a * p;
    res -= a * Ap;
    z = precondition(res);
    const double rz_next = res.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
    ++it;
  }
  return it;
}

}  // namespace dem
