// Physics guards (libdem/probes/guards.hpp): a corrupted state is a PhysicsFault
// naming the iteration, the element (the bond where one is the source) and the quantity; the
// kinetic-energy bound is the elastic energy of the loads' blocked affine deformation.
#include "support/lattice.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/probes/guards.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace dem;
using namespace dem::testing;
using Catch::Contains;

namespace {

constexpr double kA = 1e-4;  // lattice spacing [m]

Engine lattice_engine() {
  Engine e(cubic_lattice(7, kA), {glass()}, EngineSettings{});  // 343 elements
  e.set_temperature(e.reference_temperature());
  return e;
}

std::string fault_of(const Engine& e, double escape_fraction = 0.1) {
  try {
    check_state(e, escape_fraction);
  } catch (const PhysicsFault& f) {
    return f.what();
  }
  return "";
}

}  // namespace

TEST_CASE("guards: a non-finite quantity or an escaped element is a PhysicsFault naming the iteration, element and quantity",
          "[guards]") {
  Engine good = lattice_engine();
  good.set_temperature(good.reference_temperature() - 50);
  good.iterate(3);
  CHECK(fault_of(good).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();

  SECTION("a NaN position") {
    Engine e(good.state());
    e.mutable_elements().position.y[17] = nan;
    CHECK_THAT(fault_of(e), Contains("iteration 3") && Contains("element 17") && Contains("position y = nan"));
  }
  SECTION("an infinite velocity") {
    Engine e(good.state());
    e.mutable_elements().velocity.x[5] = -inf;
    CHECK_THAT(fault_of(e), Contains("element 5") && Contains("velocity x = -inf"));
  }
  SECTION("a NaN angular velocity") {
    Engine e(good.state());
    e.mutable_elements().angular_velocity.z[300] = nan;
    CHECK_THAT(fault_of(e), Contains("element 300") && Contains("angular velocity z = nan"));
  }
  SECTION("a non-finite temperature") {
    Engine e(good.state());
    e.set_temperature(nan);
    CHECK_THAT(fault_of(e), Contains("temperature is nan"));
  }
  SECTION("a NaN force names the bond it came from") {
    // Element 171 (the centre) at a NaN position: every neighbour's force sum is NaN; the first
    // element in index order with a NaN force is a neighbour below 171, its bond to 171 the source.
    Engine e(good.state());
    e.mutable_elements().position.x[171] = nan;
    e.refresh_forces();
    const std::string m = fault_of(e);
    CHECK_THAT(m, Contains("force") && Contains("nan") && Contains("from bond") && Contains("-171)"));
  }
  SECTION("an element outside the box by more than escape_fraction of its side") {
    const double side = 7 * kA;
    Engine e(good.state());
    e.mutable_elements().position.x[0] = good.box_max().x() + 0.15 * side;
    CHECK_THAT(fault_of(e), Contains("element 0 left the sample") && Contains("guards.escape_fraction 0.1"));
    CHECK(fault_of(e, 0.2).empty());  // within 20 %
    CHECK(fault_of(e, inf).empty());  // the guard off
    e.mutable_elements().position.x[0] = good.box_min().x() - 0.05 * side;  // 5 %: inside the margin
    CHECK(fault_of(e).empty());
  }
}

TEST_CASE("guards: the kinetic-energy bound is the elastic energy of the loads' blocked affine deformation", "[guards]") {
  // One material, every bond axial only under an affine stretch (no bending: the chords keep
  // their directions) and under a blocked free-length change: the beam law's elastic energy is
  // then sum k_axial (l0 eps)^2 / 2, which is what the bound says for eps = box strain or
  // alpha dT. The engine's energy comes from the beam law, the bound from the bond constants.
  const double eps = 3e-4, dT = 40;
  SECTION("an affine stretch at T0") {
    Engine e = lattice_engine();
    const EnergyGuard guard(e, 0, 0);
    ElementStore& el = e.mutable_elements();
    for (std::size_t i = 0; i < el.size(); ++i) el.position.set(i, el.reference_position.get(i) * (1 + eps));
    CHECK(guard.box_strain(e) == Approx(eps).epsilon(1e-9));
    const double E = e.elastic_energy();
    REQUIRE(E > 0);
    // the bound adds a strain of 1e-12: 2 (1e-12 / eps) relative
    CHECK(guard.bound(e) == Approx(E).epsilon(1e-7));
  }
  SECTION("the free lengths changed by alpha dT, the elements held") {
    Engine e = lattice_engine();
    const EnergyGuard guard(e, 0, 0);
    e.set_temperature(e.reference_temperature() + dT);
    const double E = e.elastic_energy();
    REQUIRE(E > 0);
    CHECK(guard.bound(e) == Approx(E).epsilon(1e-7));
    // and a run's largest load given is the bound where the state is below it
    const EnergyGuard run_guard(e, 2 * dT, 0);
    CHECK(run_guard.bound(e) == Approx(4 * E).epsilon(1e-7));
  }
}
