#include "thermodem/static/static_solver.hpp"

#include "thermodem/static/beam_tangent.hpp"
#include "thermodem/static/block_jacobi.hpp"
#include "thermodem/static/aggregation.hpp"
#include "thermodem/static/tangent_krylov.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <chrono>
#include <limits>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>

namespace dem {

using SpMat = Eigen::SparseMatrix<double>;

// The factorisation or iteration behind solve().
struct StaticSolver::Linear {
  // CG to a relative residual of 1e-4: the outer iterations correct the rest.
  static constexpr double kCgTolerance = 1e-4;
  // tangent_cg: CG on the tangent to a relative residual of 1e-4, so each Newton step gains
  // four digits.
  static constexpr double kNewtonTolerance = 1e-4;
  std::unique_ptr<ElementBlockJacobi> tangent;  // tangent_cg's smoother
  std::unique_ptr<SmoothedAggregation> coarse;   // and its coarse level
  std::variant<std::monostate, Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower>,
               Eigen::CholmodSimplicialLLT<SpMat, Eigen::Lower>,
               Eigen::ConjugateGradient<SpMat, Eigen::Lower, Eigen::IncompleteCholesky<double, Eigen::Lower>>,
               Eigen::ConjugateGradient<SpMat, Eigen::Lower, BlockJacobi>>
      s;
};

namespace {

// The 6 x 6 blocks of a bond's tangent: (i, i), (j, j) and (j, i).
struct BondBlocks {
  Eigen::Matrix<double, 6, 6> ii, jj, ji;
};
BondBlocks bond_blocks(const ElementStore& el, const BondStore& bonds, std::size_t b) {
  const Mat12 K = beam_tangent(bond_constants(el, bonds, b));
  return {K.block<6, 6>(0, 0), K.block<6, 6>(6, 6), K.block<6, 6>(6, 0)};
}

// K0's 6 x 6 diagonal blocks, one per element, summed in bond order.
std::vector<Eigen::Matrix<double, 6, 6>> diagonal_blocks(const Engine& engine, bool all_bonds) {
  const ElementStore& el = engine.elements();
  const BondStore& bonds = engine.bonds();
  std::vector<Eigen::Matrix<double, 6, 6>> diag(el.size(), Eigen::Matrix<double, 6, 6>::Zero());
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.broken[b] && !all_bonds) continue;
    const BondBlocks k = bond_blocks(el, bonds, b);
    diag[bonds.i[b]] += k.ii;
    diag[bonds.j[b]] += k.jj;
  }
  return diag;
}

// K0's lower triangle, column by column (compressed sparse columns, built in place: no triplet
// list): element e's columns hold its own block's lower part, then the blocks of the j ends of
// its intact bonds (those with i = e, in bond order, so in ascending j).
SpMat assemble(const Engine& engine, const std::vector<std::int64_t>& index, std::size_t free, bool all_bonds) {
  const ElementStore& el = engine.elements();
  const BondStore& bonds = engine.bonds();
  const std::size_t n = el.size();
  const std::vector<Eigen::Matrix<double, 6, 6>> diag = diagonal_blocks(engine, all_bonds);
  // Bonds by their i end (the builder sorts them so; any order works, in bond order per end).
  std::vector<std::uint32_t> first(n + 1, 0), order(bonds.size());
  for (std::size_t b = 0; b < bonds.size(); ++b) ++first[bonds.i[b] + 1];
  for (std::size_t e = 0; e < n; ++e) first[e + 1] += first[e];
  {
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (std::size_t b = 0; b < bonds.size(); ++b) order[next[bonds.i[b]]++] = static_cast<std::uint32_t>(b);
  }
  SpMat K(static_cast<Eigen::Index>(free), static_cast<Eigen::Index>(free));
  std::vector<int> outer(free + 1, 0);
  std::vector<int> inner;
  std::vector<double> value;
  auto push = [&](std::int64_t row, double v) {
    inner.push_back(static_cast<int>(row));
    value.push_back(v);
  };
  for (std::size_t e = 0; e < n; ++e) {
    std::vector<std::pair<std::size_t, Eigen::Matrix<double, 6, 6>>> off;  // (j, block (j, e))
    for (std::uint32_t k = first[e]; k < first[e + 1]; ++k) {
      const std::size_t b = order[k];
      if (!bonds.broken[b] || all_bonds) off.emplace_back(bonds.j[b], bond_blocks(el, bonds, b).ji);
    }
    for (int c = 0; c < 6; ++c) {
      const std::int64_t col = index[6 * e + c];
      if (col < 0) continue;
      for (int r = c; r < 6; ++r)
        if (index[6 * e + r] >= 0) push(index[6 * e + r], diag[e](r, c));
      for (const auto& [j, block] : off)
        for (int r = 0; r < 6; ++r)
          if (index[6 * j + r] >= 0) push(index[6 * j + r], block(r, c));
      outer[col + 1] = static_cast<int>(inner.size());
    }
  }
  K.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), K.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), K.innerIndexPtr());
  std::copy(value.begin(), value.end(), K.valuePtr());
  K.finalize();
  return K;
}


}  // namespace

Eigen::Matrix<double, 6, 6> rigid_modes_at(const Vec3& x, const Vec3& centre, double scale) {
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  const Vec3 r = (x - centre) / scale;
  M.block<3, 3>(0, 0).setIdentity();
  for (int a = 0; a < 3; ++a) M.block<3, 1>(0, 3 + a) = Vec3::Unit(a).cross(r);  // w x r
  M.block<3, 3>(3, 3) = Mat3::Identity() / scale;
  return M;
}

namespace {

// The elements outside the largest piece of the intact-bond graph (a damaged sample's loose
// elements and fragments): they carry no load, any place is their equilibrium, and free they
// would make the stiffness singular. The solver holds them where they are, as at rest in an
// explicit run.
std::vector<bool> fragments(const Engine& engine, std::size_t n) {
  const BondStore& bonds = engine.bonds();
  std::vector<std::size_t> root(n);
  for (std::size_t e = 0; e < root.size(); ++e) root[e] = e;
  const auto find = [&](std::size_t e) {
    while (root[e] != e) e = root[e] = root[root[e]];
    return e;
  };
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (!bonds.broken[b]) {
      const std::size_t a = find(bonds.i[b]), c = find(bonds.j[b]);
      root[std::max(a, c)] = std::min(a, c);
    }
  std::vector<std::size_t> size(root.size(), 0);
  for (std::size_t e = 0; e < root.size(); ++e) ++size[find(e)];
  const std::size_t largest = static_cast<std::size_t>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<bool> loose(n);
  for (std::size_t e = 0; e < n; ++e) loose[e] = find(e) != largest;
  return loose;
}

}  // namespace

LinearMethod default_linear_method() {
  const char* name = std::getenv("THERMODEM_STATIC_SOLVER");
  if (!name || !*name) return LinearMethod::tangent_cg;
  for (int m = 0; m < kLinearMethods; ++m)
    if (std::string(name) == kLinearMethodNames[m]) return static_cast<LinearMethod>(m);
  throw std::invalid_argument(std::string("THERMODEM_STATIC_SOLVER=") + name +
                              ": expected cholmod_supernodal, cholmod_simplicial, cg_incomplete_cholesky, "
                              "cg_block_jacobi or tangent_cg");
}

StaticSolver::StaticSolver(const Engine& engine, LinearMethod method, std::vector<std::uint8_t> held,
                           bool remove_rigid_modes, bool all_bonds)
    : method_(method), all_bonds_(all_bonds), linear_(std::make_unique<Linear>()) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const ElementStore& el = engine.elements();
  const std::size_t n = el.size();
  if (held.empty()) {
    held.assign(n, 0);
    for (std::size_t e = 0; e < n; ++e) held[e] = el.fixed[e] & (kFixX | kFixY | kFixZ);
  }
  if (held.size() != n) throw std::invalid_argument("static solver: held mask of the wrong size");
  const std::vector<bool> loose = all_bonds ? std::vector<bool>(n, false) : fragments(engine, n);
  for (std::size_t e = 0; e < n; ++e)
    if (loose[e]) held[e] = kHoldAll;
  held_ = held;
  // The rigid modes the held degrees of freedom leave the largest piece: the null space of their rows.
  double mass = 0;
  for (std::size_t e = 0; e < n; ++e) {
    centre_ += el.mass[e] * el.reference_position.get(e);
    mass += el.mass[e];
  }
  centre_ /= mass;
  scale_ = std::max(0.5 * (engine.box_max() - engine.box_min()).maxCoeff(), el.radius.empty() ? 1.0 : el.radius[0]);
  if (remove_rigid_modes) {
    Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
    for (std::size_t e = 0; e < n; ++e) {
      if (!held[e] || loose[e]) continue;
      const Eigen::Matrix<double, 6, 6> M = rigid_modes_at(el.reference_position.get(e), centre_, scale_);
      for (int d = 0; d < 6; ++d)
        if (held[e] & (1 << d)) G += M.row(d).transpose() * M.row(d);
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(G);
    const double top = std::max(eig.eigenvalues().maxCoeff(), 0.0);
    std::vector<int> free_modes;
    for (int k = 0; k < 6; ++k)
      if (eig.eigenvalues()[k] <= 1e-12 * top) free_modes.push_back(k);
    modes_.resize(6, static_cast<Eigen::Index>(free_modes.size()));
    for (std::size_t k = 0; k < free_modes.size(); ++k) modes_.col(static_cast<Eigen::Index>(k)) = eig.eigenvectors().col(free_modes[k]);
    if (!free_modes.empty()) {
      // Pin them at the element nearest the centre with nothing held: the degrees of freedom
      // along which those modes move it most independently (pivoted QR).
      std::size_t anchor = n;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t e = 0; e < n; ++e) {
        const double d = (el.reference_position.get(e) - centre_).squaredNorm();
        if (!held[e] && !loose[e] && d < best) best = d, anchor = e;
      }
      if (anchor == n) throw std::invalid_argument("static solver: no free element to pin the rigid modes at");
      const Eigen::MatrixXd N = rigid_modes_at(el.reference_position.get(anchor), centre_, scale_) * modes_;
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(N.transpose());
      for (Eigen::Index k = 0; k < modes_.cols(); ++k) held[anchor] |= static_cast<std::uint8_t>(1 << qr.colsPermutation().indices()[k]);
    }
  }
  index_.assign(6 * n, -1);
  for (std::size_t e = 0; e < n; ++e)
    for (int d = 0; d < 6; ++d)
      if (!(held[e] & (1 << d))) index_[6 * e + d] = static_cast<std::int64_t>(free_++);
  K_ = assemble(engine, index_, free_, all_bonds);
  double k_max = 0;
  for (std::size_t e = 0; e < n; ++e)
    for (int d = 0; d < 3; ++d)
      if (const std::int64_t i = index_[6 * e + static_cast<std::size_t>(d)]; i >= 0) k_max = std::max(k_max, K_.coeff(i, i));
  const double x_max = std::max(engine.box_max().cwiseAbs().maxCoeff(), engine.box_min().cwiseAbs().maxCoeff());
  force_noise_ = 8 * std::numeric_limits<double>::epsilon() * x_max * k_max;
  factorise(engine);
  if (std::getenv("THERMODEM_STATIC_DEBUG"))
    std::fprintf(stderr, "static solver %s: %zu dofs, %ld non-zeros, set up in %.3f s (CPU %.3f s), %zu bytes\n",
                 kLinearMethodNames[static_cast<int>(method)], free_, static_cast<long>(K_.nonZeros()),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                 static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC, memory_bytes());
}

void StaticSolver::factorise(const Engine& engine) {
  const std::size_t n = index_.size() / 6;
  const LinearMethod method = method_;
  auto check = [](Eigen::ComputationInfo info, const char* what) {
    if (info != Eigen::Success)
      throw std::runtime_error(std::string("static solver: ") + what +
                               " failed (the stiffness is singular: a piece of the sample is held by nothing)");
  };
  switch (method) {
    case LinearMethod::cholmod_supernodal: {
      auto& s = linear_->s.emplace<1>();
      s.compute(K_);
      check(s.info(), "the CHOLMOD factorisation");
      break;
    }
    case LinearMethod::cholmod_simplicial: {
      auto& s = linear_->s.emplace<2>();
      s.compute(K_);
      check(s.info(), "the CHOLMOD factorisation");
      break;
    }
    case LinearMethod::cg_incomplete_cholesky: {
      auto& s = linear_->s.emplace<3>();
      s.setTolerance(Linear::kCgTolerance);
      s.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(free_, 1000)));
      s.compute(K_);
      check(s.info(), "the incomplete Cholesky factorisation");
      break;
    }
    case LinearMethod::cg_block_jacobi: {
      auto& s = linear_->s.emplace<4>();
      s.setTolerance(Linear::kCgTolerance);
      s.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(free_, 1000)));
      std::vector<int> block_start;
      for (std::size_t e = 0; e < n; ++e)
        for (int d = 0; d < 6; ++d)
          if (index_[6 * e + d] >= 0) {
            block_start.push_back(static_cast<int>(index_[6 * e + d]));
            break;
          }
      s.preconditioner().set_blocks(std::move(block_start));
      s.compute(K_);
      check(s.info(), "the block-Jacobi preconditioner");
      break;
    }
    case LinearMethod::tangent_cg:
      linear_->tangent = std::make_unique<ElementBlockJacobi>(diagonal_blocks(engine, all_bonds_), *this);
      linear_->coarse = std::make_unique<SmoothedAggregation>(engine, *this, K_, *linear_->tangent);
      break;
  }
}

StaticSolver::~StaticSolver() = default;

void StaticSolver::hold_fragments(const Engine& engine) {
  loose_ = fragments(engine, engine.elements().size());
  if (std::find(loose_.begin(), loose_.end(), true) == loose_.end()) loose_.clear();
}

Eigen::VectorXd StaticSolver::solve(const Eigen::VectorXd& f) const {
  if (method_ == LinearMethod::tangent_cg) throw std::logic_error("static solver: solve() is K0 solves; tangent_cg only equilibrates");
  Eigen::VectorXd u;
  std::visit(
      [&](auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (!std::is_same_v<S, std::monostate>) {
          u = s.solve(f);
          if constexpr (std::is_base_of_v<Eigen::IterativeSolverBase<S>, S>) inner_ += static_cast<std::size_t>(s.iterations());
        }
      },
      linear_->s);
  return u;
}

std::size_t StaticSolver::memory_bytes() const {
  std::size_t bytes = static_cast<std::size_t>(K_.nonZeros()) * (sizeof(double) + sizeof(int)) +
                      (static_cast<std::size_t>(K_.cols()) + 1) * sizeof(int) + index_.size() * sizeof(std::int64_t);
  if (auto* s = std::get_if<1>(&linear_->s)) bytes += s->cholmod().memory_usage;
  if (auto* s = std::get_if<2>(&linear_->s)) bytes += s->cholmod().memory_usage;
  if (linear_->tangent) bytes += linear_->tangent->memory_bytes() + linear_->coarse->memory_bytes();
  return bytes;
}

namespace {

// Anderson acceleration (type II) of the fixed point u <- u + K0^-1 r(u), over the last kDepth
// steps: on a linear problem it is GMRES on K0^-1 Kt. The plain iteration converges at the
// rate by which K0 misses the tangent now (about 1/3 per step in a cooled two-phase sample:
// K0 lacks the prestress's geometric stiffness in the thin beams' bending); accelerated, a few
// steps take it to round-off. Dot products in one order: deterministic.
class Anderson {
 public:
  static constexpr std::size_t kDepth = 8;
  // The step to take from the preconditioned residual f = K0^-1 r at the current point.
  Eigen::VectorXd step(const Eigen::VectorXd& f) {
    if (have_last_) {
      dF_.push_back(f - f_last_);
      dX_.push_back(step_last_);
      if (dF_.size() > kDepth) dF_.erase(dF_.begin()), dX_.erase(dX_.begin());
    }
    Eigen::VectorXd d = f;
    const std::size_t m = dF_.size();
    if (m > 0) {
      Eigen::MatrixXd G(m, m);
      Eigen::VectorXd b(m);
      for (std::size_t i = 0; i < m; ++i) {
        b[i] = dF_[i].dot(f);
        for (std::size_t j = 0; j <= i; ++j) G(i, j) = G(j, i) = dF_[i].dot(dF_[j]);
      }
      G.diagonal() *= 1.0 + 1e-12;  // against exactly dependent columns
      const Eigen::VectorXd gamma = G.ldlt().solve(b);
      for (std::size_t i = 0; i < m; ++i) d -= gamma[i] * (dX_[i] + dF_[i]);
    }
    f_last_ = f;
    step_last_ = d;
    have_last_ = true;
    return d;
  }
  void reset() {
    dF_.clear();
    dX_.clear();
    have_last_ = false;
  }

 private:
  std::vector<Eigen::VectorXd> dF_, dX_;
  Eigen::VectorXd f_last_, step_last_;
  bool have_last_ = false;
};

}  // namespace

StaticReport StaticSolver::equilibrate(Engine& engine) const {
  constexpr int kMaxIterations = 60;
  ElementStore& el = engine.mutable_elements();
  const std::size_t n = el.size();
  for (int a = 0; a < 3; ++a) {
    std::fill_n(el.velocity.component(a), n, 0.0);
    std::fill_n(el.angular_velocity.component(a), n, 0.0);
  }
  StaticReport rep;
  engine.refresh_forces();
  Eigen::VectorXd r = free_forces(engine, *this);
  rep.residual_start = r.size() ? r.lpNorm<Eigen::Infinity>() : 0.0;
  double last = rep.residual_start;
  // The forces' scale: the start, or the thermal load now when larger (a start already near
  // equilibrium, a predicted one); the force sums' round-off is about 1e-11 of it.
  const double dT = engine.temperature() - engine.reference_temperature();
  const double scale = std::max(rep.residual_start, engine.max_temperature_offset() != 0 ? thermal_load(engine, *this, dT).lpNorm<Eigen::Infinity>() : 0.0);
  Anderson anderson;
  // Until the residual is round-off: below 1e-14 of the scale, or stalled once below 1e-6 of it.
  while (rep.iterations < kMaxIterations && last > 1e-14 * scale) {
    Eigen::VectorXd du;
    const std::size_t inner_before = inner_;
    if (linear_->tangent) inner_ += static_cast<std::size_t>(tangent_solve(engine, *this, *linear_->tangent, linear_->coarse.get(), r, Linear::kNewtonTolerance, du));
    else du = anderson.step(solve(r));
    displace(engine, *this, du);
    engine.refresh_forces();
    r = free_forces(engine, *this);
    ++rep.iterations;
    const double now = r.lpNorm<Eigen::Infinity>();
    if (std::getenv("THERMODEM_STATIC_DEBUG")) std::fprintf(stderr, "newton %d: %.3e -> %.3e (|du| %.3e, %zu CG iterations)\n", rep.iterations, last, now, du.lpNorm<Eigen::Infinity>(), inner_ - inner_before);
    // Stalled: a step gaining less than it should (Newton: ten times the inner tolerance;
    // Anderson: half) once at round-off's level: 1e-6 of the scale, or the positions' round-off
    // (a sample at rest, whose residual is that round-off: no step lowers it).
    const double gain = linear_->tangent ? 10 * Linear::kNewtonTolerance : 0.5;
    const bool stalled = now > gain * last && now < std::max(1e-6 * scale, force_noise_);
    if (now > 10 * last) anderson.reset();
    last = now;
    if (stalled) break;
  }
  if (modes_.cols() > 0) {
    remove_rigid_motion(engine);
    engine.refresh_forces();
    last = free_forces(engine, *this).lpNorm<Eigen::Infinity>();
  }
  rep.residual_end = last;
  rep.inner_iterations = inner_;
  return rep;
}

void StaticSolver::remove_rigid_motion(Engine& engine) const {
  ElementStore& el = engine.mutable_elements();
  const std::size_t n = el.size();
  const Eigen::Index m = modes_.cols();
  // Least squares over the free modes, weighted by mass and inertia (scaled as the modes).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  for (std::size_t e = 0; e < n; ++e) {
    const Eigen::Matrix<double, 6, 6> M = rigid_modes_at(el.reference_position.get(e), centre_, scale_);
    const Eigen::MatrixXd P = M * modes_;
    Eigen::Matrix<double, 6, 1> w;
    w << el.mass[e], el.mass[e], el.mass[e], el.inertia[e], el.inertia[e], el.inertia[e];
    const Eigen::AngleAxisd turn(el.orientation.get(e));
    Eigen::Matrix<double, 6, 1> u;
    u.head<3>() = el.position.get(e) - el.reference_position.get(e);
    u.tail<3>() = turn.angle() * turn.axis();
    A += P.transpose() * w.asDiagonal() * P;
    y += P.transpose() * w.asDiagonal() * u;
  }
  const Eigen::VectorXd a = A.ldlt().solve(y);
  const Eigen::Matrix<double, 6, 1> c = modes_ * a;  // (t, w / scale)
  const Vec3 t = c.head<3>(), w = c.tail<3>() / scale_;
  const Mat3 Rt = (w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()) : Eigen::AngleAxisd(0, Vec3::UnitX()))
                      .toRotationMatrix()
                      .transpose();
  const Quat qt(Rt);
  for (std::size_t e = 0; e < n; ++e) {
    const Vec3 x = el.position.get(e);
    Vec3 moved = centre_ + Rt * (x - centre_ - t);
    for (int d = 0; d < 3; ++d)  // held components keep their values exactly
      if (held_[e] & (1 << d)) moved[d] = x[d];
    el.position.set(e, moved);
    el.orientation.set(e, (qt * el.orientation.get(e)).normalized());
  }
}

Eigen::VectorXd thermal_load(const Engine& engine, const StaticSolver& solver, double dT) {
  const ElementStore& el = engine.elements();
  const BondStore& bonds = engine.bonds();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(solver.free_count()));
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.broken[b]) continue;
    const BondConstants c = bond_constants(el, bonds, b);
    const Vec3 e0 = c.frame0 * Vec3::UnitX();
    const Vec3 push = c.k_axial * c.l0 * c.alpha * bond_offset(bonds, b, dT) * e0;  // on j; -push on i
    for (int d = 0; d < 3; ++d) {
      if (const std::int64_t k = solver.free_index(bonds.i[b], d); k >= 0) f[k] -= push[d];
      if (const std::int64_t k = solver.free_index(bonds.j[b], d); k >= 0) f[k] += push[d];
    }
  }
  return f;
}

}  // namespace dem
