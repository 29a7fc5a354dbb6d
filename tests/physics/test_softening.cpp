// The softening failure rule (failure/softening.hpp): a bond driven through the whole law
// dissipates G_f times its facet area; the law in the limit G_f -> 0 is the paper's rule; the
// rule's state resumes bit for bit from both checkpoint encodings and does not depend on the
// thread count.
#include "support/lattice.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/failure/softening.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

using namespace dem;

namespace {

constexpr double kGlassG = 7.8;  // J/m^2: (0.75 MPa m^0.5)^2 / 72 GPa

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same(const Vec3Array& a, const Vec3Array& b) { return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z); }
bool same(const QuatArray& a, const QuatArray& b) {
  return same(a.w, b.w) && same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(const std::vector<SofteningBond>& a, const std::vector<SofteningBond>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const SofteningBond &p = a[k], &q = b[k];
    const double x[] = {p.peak_opening_m, p.final_opening_m, p.max_opening_m, p.keep};
    const double y[] = {q.peak_opening_m, q.final_opening_m, q.max_opening_m, q.keep};
    if (p.bond != q.bond || p.element != q.element || std::memcmp(x, y, sizeof x) != 0) return false;
  }
  return true;
}

// The motion, the broken flags, the softening bonds and the crack measure, bit for bit.
void check_same_state(const Engine& a, const Engine& b) {
  CHECK(a.iteration() == b.iteration());
  CHECK(same(a.elements().position, b.elements().position));
  CHECK(same(a.elements().velocity, b.elements().velocity));
  CHECK(same(a.elements().orientation, b.elements().orientation));
  CHECK(same(a.elements().angular_velocity, b.elements().angular_velocity));
  CHECK(same(a.elements().force, b.elements().force));
  CHECK(a.bonds().broken == b.bonds().broken);
  CHECK(same(a.bonds().softening, b.bonds().softening));
  CHECK(a.broken_bonds() == b.broken_bonds());
  CHECK(a.crack_area_density() == b.crack_area_density());
  CHECK(a.dissipated_crack_area_density() == b.dissipated_crack_area_density());
  CHECK(a.break_log().size() == b.break_log().size());
}

// A G_f that makes the shaken lattice's bonds soften over many iterations: a few times the
// energy its bonds store at sigma_f on their facet (the law's peak with the floor).
constexpr double kLatticeG = 0.05;

}  // namespace

TEST_CASE("the softening law: 1 - d linear in the force, 0 past delta_f", "[failure][softening]") {
  // Equivalent force (1 - d) kappa falls linearly from kappa_0 at kappa_0 to 0 at delta_f.
  const double k0 = 1e-8, kf = 5e-8;
  CHECK(softening_keep(k0, kf, 0.5 * k0) == 1.0);
  CHECK(softening_keep(k0, kf, k0) == 1.0);
  for (double w : {1.5e-8, 2e-8, 3e-8, 4.9e-8})
    CHECK(softening_keep(k0, kf, w) * w == Approx(k0 * (kf - w) / (kf - k0)).epsilon(1e-14));
  CHECK(softening_keep(k0, kf, kf) == 0.0);
  CHECK(softening_keep(k0, kf, 2 * kf) == 0.0);
  for (double w : {0.1 * k0, k0, 2 * k0}) CHECK(softening_keep(k0, 0.5 * k0, w) == 0.0);  // delta_f <= kappa_0: at once
}

TEST_CASE("the dissipated share is the integral of U dd over G_f A", "[failure][softening]") {
  // Midpoint quadrature of U dd = (k w^2 / 2) d(1 - keep(w)) on a monotonic opening, k = 1, over
  // the energy to d = 1, kappa_0 delta_f / 2: 2e5 steps, the quadrature error below 1e-9.
  const double k0 = 1e-8, kf = 5e-8;
  const int n = 200000;
  double dissipated = 0;
  for (int s = 0; s < n; ++s) {
    const double a = k0 + (kf - k0) * s / n, b = k0 + (kf - k0) * (s + 1) / n, w = 0.5 * (a + b);
    dissipated += 0.5 * w * w * (softening_keep(k0, kf, a) - softening_keep(k0, kf, b));
    if ((s + 1) % (n / 8) == 0)
      CHECK(softening_dissipated_share(k0, kf, b) == Approx(dissipated / (0.5 * k0 * kf)).epsilon(1e-9));
  }
  CHECK(softening_dissipated_share(k0, kf, 0.5 * k0) == 0.0);  // elastic below kappa_0
  CHECK(softening_dissipated_share(k0, kf, 2 * kf) == 1.0);
  CHECK(softening_dissipated_share(k0, 0.5 * k0, k0) == 1.0);  // breaks at once
}

TEST_CASE("a bond pulled through the whole softening law dissipates G_f times its facet area",
          "[failure][softening]") {
  // Two elements 1e-4 m apart along x in a 2e-4 x 1e-4 x 1e-4 m box: their Voronoi facet is the
  // plane x = 5e-5 m clipped to the box, 1e-8 m^2. Both held (translations imposed, no
  // velocity), element 1 moved along x step by step: a pure tension, no moment.
  SampleGeometry g = testing::bonded_pair();
  g.box_min = Vec3(-5e-5, -5e-5, -5e-5);
  g.box_max = Vec3(1.5e-4, 5e-5, 5e-5);
  Material m = testing::glass();
  m.sigma_f_mu_Pa = 1e6;  // onset at a bond force 6 Omega sigma_f / L = 0.06 N (Omega = 1e-12 m^3)
  m.fracture_energy_J_per_m2 = kGlassG;
  EngineSettings s;
  s.failure_rule = FailureRule::softening;
  Engine e(g, {m}, s);
  const double area = e.bonds().facet_area[0];
  REQUIRE(area == Approx(1e-8).epsilon(1e-9));
  ElementStore& el = e.mutable_elements();
  for (std::size_t k = 0; k < 2; ++k) el.fixed[k] = kFixX | kFixY | kFixZ;
  const double k_axial = bond_constants(el, e.bonds(), 0).k_axial;
  // The peak at onset (0.06 N) lies above the floor sigma_f A = 0.01 N, so kappa_0 is the opening
  // at onset and delta_f = 2 G_f A / F_0 = 2.6e-6 m, some 190 kappa_0: steps of delta_f / 20000.
  const double delta_f_estimate = 2.0 * kGlassG * area / 0.06;
  const double step = delta_f_estimate / 20000;
  const double x0 = el.position.x[1];
  double work = 0, previous_force = 0, previous_opening = 0;
  bool saw_softening = false;
  const double volume = 2e-4 * 1e-4 * 1e-4;
  double worst_S_G = 0;  // S_G against the energy balance while the bond softens: relative
  for (int n = 1; e.broken_bonds() == 0 && n < 40000; ++n) {
    const double opening = n * step;
    el.position.x[1] = x0 + opening;
    e.iterate(1);  // forces at this opening with the last d, then d from this opening
    const double force = el.force.x[1];  // on element 1, -k delta (1 - d)
    work += 0.5 * (previous_force + force) * (previous_opening - opening);  // -F dx: work done on the bond
    previous_force = force;
    previous_opening = opening;
    saw_softening = saw_softening || (e.softening_bonds() == 1 && e.bonds().softening[0].keep < 1);
    // Dissipated = work done - the energy the bond holds, F w / 2 on its secant. The force is
    // this step's, with the d of the step before: the balance lags by one step (1/20000 of
    // delta_f), so it is compared once a tenth of G_f A is spent, where that lag is < 0.1 %.
    const double dissipated = work - 0.5 * std::abs(force) * opening;
    if (e.softening_bonds() == 1 && dissipated > 0.1 * kGlassG * area)
      worst_S_G = std::max(worst_S_G, std::abs(e.dissipated_crack_area_density() * volume * kGlassG / dissipated - 1));
  }
  CHECK(worst_S_G < 0.01);
  CHECK(e.dissipated_crack_area_density() == e.crack_area_density());  // broken: the whole facet
  REQUIRE(saw_softening);
  REQUIRE(e.broken_bonds() == 1);
  CHECK(e.softening_bonds() == 0);
  CHECK(e.crack_area_density() == Approx(area / (2e-4 * 1e-4 * 1e-4)).epsilon(1e-12));
  // The work done on the bond up to d = 1 is all dissipated (no energy left in it): G_f A, within
  // 1 % (the explicit update lags d by one step of delta_f / 20000).
  INFO("k_axial " << k_axial << " N/m, work " << work << " J, G_f A " << kGlassG * area << " J");
  CHECK(work == Approx(kGlassG * area).epsilon(0.01));
}

TEST_CASE("the softening rule with a vanishing G_f breaks what the paper's rule breaks, bit for bit",
          "[failure][softening]") {
  // delta_f = 2 G_f A / (k kappa_0) falls below kappa_0: each bond entering the law breaks at once.
  const auto paper = testing::shaken_lattice(1, FailureRule::paper, 0);
  const auto soft = testing::shaken_lattice(1, FailureRule::softening, 1e-30);
  paper->iterate(300);
  soft->iterate(300);
  REQUIRE(paper->broken_bonds() > 0);
  CHECK(soft->softening_bonds() == 0);
  CHECK(paper->broken_bonds() == soft->broken_bonds());
  CHECK(same(paper->elements().position, soft->elements().position));
  CHECK(same(paper->elements().velocity, soft->elements().velocity));
  CHECK(paper->bonds().broken == soft->bonds().broken);
  CHECK(paper->dissipated_crack_area_density() == paper->crack_area_density());  // no bond softens
  CHECK(soft->dissipated_crack_area_density() == soft->crack_area_density());
}

TEST_CASE("softening bonds: the same bits on 1 and 2 threads", "[failure][softening][threads][determinism]") {
  const auto one = testing::shaken_lattice(1, FailureRule::softening, kLatticeG);
  const auto two = testing::shaken_lattice(2, FailureRule::softening, kLatticeG);
  one->iterate(300);
  two->iterate(300);
  REQUIRE(one->softening_bonds() > 0);  // the law is under way...
  REQUIRE(one->broken_bonds() > 0);     // ...and has broken bonds
  check_same_state(*one, *two);
}

TEST_CASE("a checkpoint mid-softening resumes bit for bit from both encodings", "[failure][softening][checkpoint]") {
  const auto original = testing::shaken_lattice(1, FailureRule::softening, kLatticeG);
  original->iterate(200);
  REQUIRE(original->softening_bonds() > 0);
  REQUIRE(std::any_of(original->bonds().softening.begin(), original->bonds().softening.end(),
                      [](const SofteningBond& s) { return s.keep < 1; }));
  const Checkpoint c = make_checkpoint(*original, StepperState{});
  const std::vector<std::byte> buffer = serialize_checkpoint(c);
  const Checkpoint from_buffer = deserialize_checkpoint(buffer.data(), buffer.size());
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("thermodem-test-softening-" + std::to_string(::getpid()) + ".h5");
  write_checkpoint(c, file);
  const Checkpoint from_file = read_checkpoint(file);
  std::filesystem::remove(file);
  CHECK(from_file.engine.settings.failure_rule == FailureRule::softening);
  CHECK(from_file.engine.materials[0].fracture_energy_J_per_m2 == kLatticeG);
  Engine a(from_buffer.engine), b(from_file.engine);
  check_same_state(*original, a);
  check_same_state(*original, b);
  const std::size_t broken_before = original->broken_bonds();
  original->iterate(150);
  a.iterate(150);
  b.iterate(150);
  CHECK(original->broken_bonds() > broken_before);  // the law broke more bonds after the restart
  check_same_state(*original, a);
  check_same_state(*original, b);
}

TEST_CASE("the softening bonds' openings, vectorised, are equivalent_opening()'s bits", "[failure][softening]") {
  const auto e = testing::shaken_lattice(1, FailureRule::softening, kLatticeG);
  e->iterate(200);
  REQUIRE(e->softening_bonds() > 8);
  // Each element turned by up to 0.3 rad about a random axis: relative twists both within the
  // lanes' polynomial (|tan(psi / 2)| <= 0.05, 5.7 degrees) and beyond it (equivalent_opening()).
  ElementStore& el = e->mutable_elements();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k < el.size(); ++k) {
    const Vec3 axis = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Quat turn(Eigen::AngleAxisd(0.3 * std::fabs(u(rng)), axis));
    el.orientation.set(k, (turn * el.orientation.get(k)).normalized());
  }
  const BondStore& bonds = e->bonds();
  for (const double dT : {0.0, -250.0}) {
    SofteningScratch s;
    softening_openings(el, bonds, dT, s);
    REQUIRE(s.opening.size() == bonds.softening.size());
    std::size_t beyond = 0, differ = 0;
    for (std::size_t k = 0; k < bonds.softening.size(); ++k) {
      const double w = equivalent_opening(el, bonds, bonds.softening[k].bond, dT);
      differ += std::memcmp(&w, &s.opening[k], sizeof w) != 0;
      beyond += s.redo[k] != 0;
    }
    INFO("dT " << dT << ": " << bonds.softening.size() << " bonds, " << beyond << " beyond the polynomial");
    CHECK(differ == 0);
    CHECK(beyond > 0);
    CHECK(beyond < bonds.softening.size());
  }
}

TEST_CASE("the softening rule refuses a breakable material without a fracture energy", "[failure][softening]") {
  Material m = testing::glass();
  m.sigma_f_mu_Pa = 1e6;
  EngineSettings s;
  s.failure_rule = FailureRule::softening;
  CHECK_THROWS_WITH(Engine(testing::bonded_pair(), {m}, s), Catch::Contains("fracture energy"));
  m.sigma_f_mu_Pa = std::numeric_limits<double>::infinity();  // unbreakable: needs none
  CHECK_NOTHROW(Engine(testing::bonded_pair(), {m}, s));
}
