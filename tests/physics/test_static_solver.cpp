// The static solver (libdem/static) against the beam's closed forms, free thermal expansion,
// the engine's own forces and its determinism.
#include "support/lattice.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/probes/probes.hpp"
#include "thermodem/static/beam_tangent.hpp"
#include "thermodem/static/static_solver.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

using namespace dem;

namespace {

// A bonded pair along unit direction d, element 0 clamped (all six degrees of freedom held).
struct Cantilever {
  Engine engine;
  StaticSolver solver;
  double L, E, G, r;
  explicit Cantilever(const Vec3& d)
      : engine(pair_along(d), {testing::glass()}, EngineSettings{}),
        solver(engine, LinearMethod::cholmod_supernodal, {kHoldAll, 0}, false) {
    L = 1e-4;
    E = testing::glass().E_mu_Pa;
    G = testing::glass().shear_modulus();
    r = testing::glass().R_mu * 5e-5;  // R_mu (r_i + r_j) / 2
  }
  static SampleGeometry pair_along(const Vec3& d) {
    SampleGeometry g = testing::bonded_pair();
    g.position[1] = 1e-4 * d;
    return g;
  }
  double EI() const { return E * kPi * std::pow(r, 4) / 4; }
  // The tip's generalised displacement under a generalised force on element 1 (6 components).
  Eigen::Matrix<double, 6, 1> tip(const Eigen::Matrix<double, 6, 1>& load) const {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(6);
    for (int d = 0; d < 6; ++d) f[solver.free_index(1, d)] = load[d];
    const Eigen::VectorXd u = solver.solve(f);
    Eigen::Matrix<double, 6, 1> out;
    for (int d = 0; d < 6; ++d) out[d] = u[solver.free_index(1, d)];
    return out;
  }
};

Eigen::Matrix<double, 6, 1> load(const Vec3& force, const Vec3& moment) {
  Eigen::Matrix<double, 6, 1> g;
  g << force, moment;
  return g;
}

// A transverse unit vector to d.
Vec3 normal_to(const Vec3& d) { return d.unitOrthogonal(); }

// The 4 x 4 x 4 lattice with a 2 x 2 x 2 core of the inclusion phase (series interface bonds).
SampleGeometry two_phase_lattice() {
  SampleGeometry g = testing::cubic_lattice(4, 1e-4);
  for (std::size_t e = 0; e < g.size(); ++e) {
    const Vec3 c = g.position[e] / 1e-4;
    if (c.minCoeff() > 1 && c.maxCoeff() < 3) g.phase[e] = Phase::inclusion;
  }
  return g;
}
std::vector<Material> two_materials() {
  Material inc = testing::glass();
  inc.name = "alumina";
  inc.E_mu_Pa = 2.5e13;
  inc.alpha_mu_per_K = 7.6e-6;
  return {testing::glass(), inc};
}

}  // namespace

TEST_CASE("a static cantilever meets the beam's closed forms to 1e-10", "[static]") {
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0.48, -0.6, 0.64).normalized(), Vec3(0, 0, -1)}) {
    const Cantilever c(d);
    const double L = c.L, EI = c.EI(), ES = c.E * kPi * c.r * c.r, GJ = c.G * kPi * std::pow(c.r, 4) / 2;
    const Vec3 n = normal_to(d), axis = d.cross(n);  // a rotation about axis tilts d toward n
    const double P = 1e-3, M = 1e-7;
    // Axial: P L / (E S).
    Eigen::Matrix<double, 6, 1> u = c.tip(load(P * d, Vec3::Zero()));
    CHECK(u.head<3>().dot(d) == Approx(P * L / ES).epsilon(1e-10));
    CHECK(u.head<3>().cross(d).norm() < 1e-10 * P * L / ES);
    // Tip force: deflection P L^3 / (3 EI), rotation P L^2 / (2 EI).
    u = c.tip(load(P * n, Vec3::Zero()));
    CHECK(u.head<3>().dot(n) == Approx(P * L * L * L / (3 * EI)).epsilon(1e-10));
    CHECK(u.tail<3>().dot(axis) == Approx(P * L * L / (2 * EI)).epsilon(1e-10));
    CHECK(std::fabs(u.head<3>().dot(d)) < 1e-10 * P * L * L * L / EI);
    // Tip moment: deflection M L^2 / (2 EI), rotation M L / EI.
    u = c.tip(load(Vec3::Zero(), M * axis));
    CHECK(u.head<3>().dot(n) == Approx(M * L * L / (2 * EI)).epsilon(1e-10));
    CHECK(u.tail<3>().dot(axis) == Approx(M * L / EI).epsilon(1e-10));
    // Torsion: T L / (G J).
    u = c.tip(load(Vec3::Zero(), M * d));
    CHECK(u.tail<3>().dot(d) == Approx(M * L / GJ).epsilon(1e-10));
    CHECK(u.head<3>().norm() < 1e-10 * M * L * L / EI);
  }
}

TEST_CASE("the beam tangent is the law's derivative at bonding", "[static]") {
  // K0 d against the change of the engine's forces for a small d (1e-7 of the chord, rotations
  // 1e-7 rad): they agree to first order, the rest O(1e-7) relative.
  Engine engine(two_phase_lattice(), two_materials(), EngineSettings{});
  const StaticSolver solver(engine);  // one element's six degrees of freedom pinned
  Eigen::VectorXd d(static_cast<Eigen::Index>(solver.free_count()));
  for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = std::sin(1.7 * static_cast<double>(k) + 0.3);
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    Vec3 u = el.position.get(e), th;
    auto at = [&](int a) { return solver.free_index(e, a) >= 0 ? d[solver.free_index(e, a)] : 0.0; };
    for (int a = 0; a < 3; ++a) u[a] += 1e-11 * at(a);
    for (int a = 0; a < 3; ++a) th[a] = 1e-7 * at(3 + a);
    el.position.set(e, u);
    if (th.norm() > 0) el.orientation.set(e, Quat(Eigen::AngleAxisd(th.norm(), th.normalized())));
  }
  engine.refresh_forces();
  Eigen::VectorXd step(d.size()), f(d.size());
  for (std::size_t e = 0; e < el.size(); ++e)
    for (int a = 0; a < 6; ++a) {
      const auto k = solver.free_index(e, a);
      if (k < 0) continue;
      step[k] = (a < 3 ? 1e-11 : 1e-7) * d[k];
      f[k] = a < 3 ? el.force.get(e)[a] : el.torque.get(e)[a - 3];
    }
  const Eigen::VectorXd Kd = solver.stiffness().selfadjointView<Eigen::Lower>() * step;
  CHECK((f + Kd).norm() < 1e-6 * Kd.norm());
}

TEST_CASE("a free lattice expands statically by alpha dT L exactly, with no residual force", "[static]") {
  for (const double dT : {-430.0, 200.0}) {
    Engine engine(testing::cubic_lattice(4, 1e-4), {testing::glass()}, EngineSettings{});
    const Vec3 L0 = probe_box(engine).length;
    const StaticSolver solver(engine);
    // The linear solve: every pair of elements moves apart by alpha dT times its distance.
    const Eigen::VectorXd u = solver.solve(thermal_load(engine, solver, dT));
    const double alpha = testing::glass().alpha_mu_per_K;
    const ElementStore& el = engine.elements();
    auto disp = [&](std::size_t e) {
      Vec3 v;
      for (int a = 0; a < 3; ++a) {
        const auto k = solver.free_index(e, a);
        v[a] = k >= 0 ? u[k] : 0.0;
      }
      return v;
    };
    double worst = 0;
    for (std::size_t e = 1; e < el.size(); ++e) {
      const Vec3 expected = alpha * dT * (el.reference_position.get(e) - el.reference_position.get(0));
      worst = std::max(worst, (disp(e) - disp(0) - expected).norm() / (alpha * std::fabs(dT) * 4e-4));
    }
    CHECK(worst < 1e-10);
    // The engine at the temperature, equilibrated: the lengths and a round-off residual.
    engine.set_temperature(engine.reference_temperature() + dT);
    const StaticReport rep = solver.equilibrate(engine);
    for (int a = 0; a < 3; ++a) CHECK(probe_box(engine).length[a] == Approx(L0[a] * (1 + alpha * dT)).epsilon(1e-13));
    CHECK(rep.residual_end < 1e-12 * rep.residual_start);
  }
}

TEST_CASE("the thermal load is the engine's force at bonding", "[static]") {
  Engine engine(two_phase_lattice(), two_materials(), EngineSettings{});
  const StaticSolver solver(engine);
  const double dT = -300;
  const Eigen::VectorXd f = thermal_load(engine, solver, dT);
  engine.set_temperature(engine.reference_temperature() + dT);
  engine.refresh_forces();
  double worst = 0;
  for (std::size_t e = 0; e < engine.elements().size(); ++e)
    for (int a = 0; a < 3; ++a)
      if (const auto k = solver.free_index(e, a); k >= 0)
        worst = std::max(worst, std::fabs(engine.elements().force.get(e)[a] - f[k]));
  CHECK(worst < 1e-12 * f.lpNorm<Eigen::Infinity>());
}

TEST_CASE("a static two-phase cooling leaves the engine's forces at round-off", "[static]") {
  Engine engine(two_phase_lattice(), two_materials(), EngineSettings{});
  engine.set_temperature(engine.reference_temperature() - 430);
  const StaticSolver solver(engine);
  const StaticReport rep = solver.equilibrate(engine);
  INFO("iterations " << rep.iterations << ", residual " << rep.residual_start << " -> " << rep.residual_end);
  CHECK(rep.residual_end < 1e-12 * rep.residual_start);
  // The whole engine (free elements: all) agrees: its largest element force is the residual.
  CHECK(max_element_force(engine) < 1e-12 * rep.residual_start);
  CHECK(rep.iterations < 12);
}

TEST_CASE("a sample off its equilibrium by the positions' round-off alone stops at once", "[static]") {
  // At its bonding temperature, each element moved by one ulp: a residual that no displacement
  // lowers (a step's du is itself at the ulp). The solve stops within two Newton steps instead of
  // spending its iteration budget on round-off; the state stays at round-off.
  Engine engine(two_phase_lattice(), two_materials(), EngineSettings{});
  ElementStore& el = engine.mutable_elements();
  for (std::size_t e = 0; e < el.size(); ++e) {
    Vec3 x = el.position.get(e);
    x[e % 3] = std::nextafter(x[e % 3], e % 2 ? 1.0 : -1.0);
    el.position.set(e, x);
  }
  engine.refresh_forces();
  const StaticSolver solver(engine);
  const StaticReport rep = solver.equilibrate(engine);
  INFO("iterations " << rep.iterations << ", residual " << rep.residual_start << " -> " << rep.residual_end);
  REQUIRE(rep.residual_start > 0);
  CHECK(rep.iterations <= 2);
  // Round-off stays round-off: within a decade of where it started.
  CHECK(rep.residual_end < 10 * rep.residual_start);
}

TEST_CASE("every linear method reaches the same equilibrium of a tensile test", "[static]") {
  auto pulled = [](LinearMethod m, int threads) {
    EngineSettings s;
    s.threads = threads;
    Engine engine(two_phase_lattice(), two_materials(), s);
    engine.set_temperature(engine.reference_temperature() - 100);
    engine.impose_face_velocity(Face::x_minus, 0, 0.0);
    engine.impose_face_velocity(Face::x_plus, 0, 0.0);
    ElementStore& el = engine.mutable_elements();
    for (const Index e : engine.faces()[1]) el.position.x[e] += 1e-8;
    const StaticSolver solver(engine, m);
    const StaticReport rep = solver.equilibrate(engine);
    CHECK(rep.residual_end < 1e-11 * rep.residual_start);
    return engine.state().elements;
  };
  const ElementStore ref = pulled(LinearMethod::cholmod_supernodal, 1);
  // Bit for bit on two threads (CHOLMOD and the matrix-free Newton); the other methods to their
  // residuals.
  for (const LinearMethod m : {LinearMethod::cholmod_supernodal, LinearMethod::tangent_cg}) {
    const ElementStore one = pulled(m, 1), two = pulled(m, 2);
    CHECK(std::memcmp(one.position.x.data(), two.position.x.data(), one.position.x.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(one.orientation.w.data(), two.orientation.w.data(), one.orientation.w.size() * sizeof(double)) == 0);
  }
  for (const LinearMethod m : {LinearMethod::cholmod_simplicial, LinearMethod::cg_incomplete_cholesky,
                               LinearMethod::cg_block_jacobi, LinearMethod::tangent_cg}) {
    const ElementStore other = pulled(m, 1);
    double worst = 0;
    for (std::size_t e = 0; e < ref.size(); ++e)
      worst = std::max(worst, (other.position.get(e) - ref.position.get(e)).norm());
    INFO("method " << kLinearMethodNames[static_cast<int>(m)] << ": " << worst << " m");
    // Residuals of 1e-11 of the start times K0's condition number (below 1e5 here): 1e-6 of the
    // imposed displacement.
    CHECK(worst < 1e-6 * 1e-8);
  }
}

TEST_CASE("a loose element of a damaged sample stays where it is and the rest reaches equilibrium", "[static]") {
  EngineState st = Engine(two_phase_lattice(), two_materials(), EngineSettings{}).state();
  for (std::size_t b = 0; b < st.bonds.size(); ++b)  // element 0 (a corner) loses all its bonds
    if (st.bonds.i[b] == 0 || st.bonds.j[b] == 0) st.bonds.broken[b] = 1;
  for (const LinearMethod m : {LinearMethod::cholmod_supernodal, LinearMethod::tangent_cg}) {
    Engine engine(st);
    engine.set_temperature(engine.reference_temperature() - 300);
    const Vec3 corner = engine.elements().position.get(0);
    const StaticSolver solver(engine, m);
    for (int d = 0; d < 6; ++d) CHECK(solver.free_index(0, d) < 0);
    const StaticReport rep = solver.equilibrate(engine);
    INFO("method " << kLinearMethodNames[static_cast<int>(m)]);
    CHECK(rep.residual_end < 1e-12 * rep.residual_start);
    CHECK(max_element_force(engine) < 1e-12 * rep.residual_start);
    CHECK(engine.elements().position.get(0) == corner);
  }
}
