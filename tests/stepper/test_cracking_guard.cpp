// The quasi-static guard of a cracking ramp (guards.cracking_kinetic_ratio, libdem/probes/guards.hpp):
// a dilatometry's K / U over its ramp after the first break, the mean it is judged by, read
// without changing the ramp's bits, and the warning stage_end_warnings() makes of it.
#include "support/lattice.hpp"
#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

using namespace dem;

namespace {

constexpr double kT0 = 723.15;

DilatometryStage cooling(double dT_per_iteration_K) {
  DilatometryStage d;
  d.delta_T_K = -400;
  d.dT_per_iteration_K = dT_per_iteration_K;
  d.relax_iterations = 0;
  return d;
}

bool same_positions(const Engine& a, const Engine& b) {
  const ElementStore &x = a.elements(), &y = b.elements();
  if (x.size() != y.size()) return false;
  for (std::size_t e = 0; e < x.size(); ++e) {
    const Vec3 p = x.position.get(e), q = y.position.get(e);
    if (std::memcmp(p.data(), q.data(), sizeof(double) * 3) != 0) return false;
  }
  return true;
}

const GuardWarning* find(const std::vector<GuardWarning>& w, const std::string& quantity) {
  for (const GuardWarning& x : w)
    if (x.quantity == quantity) return &x;
  return nullptr;
}

}  // namespace

TEST_CASE("a fixed dilatometry's K / U after its first break: every 20th iteration, the ramp's bits unchanged",
          "[guards][ramp]") {
  const DilatometryStage d = cooling(1.0);
  Engine run_engine = testing::cracking_inclusion_engine(3e7);
  Engine bare = testing::cracking_inclusion_engine(3e7);
  DilatometryRun run(run_engine, d);
  // The same ramp by hand (ramp_temperature, iterate), K / U recomputed where the runner samples it.
  double sum = 0, peak = 0;
  std::uint64_t n = 0;
  bool broken = false;
  for (std::uint64_t k = 1; !run.done(); ++k) {
    run.step();
    bare.set_temperature(ramp_temperature(d, kT0, k));
    bare.iterate();
    broken = broken || bare.broken_bonds() > 0;
    if (broken && bare.iteration() % kRampEnergyEvery == 0) {
      const double r = bare.kinetic_energy() / bare.elastic_energy();
      sum += r, peak = std::max(peak, r), ++n;
    }
  }
  CHECK(same_positions(run_engine, bare));  // the sampling reads the state only
  const DilatometryResult r = run.result();
  REQUIRE(r.broken_end > 0);
  REQUIRE(n > 5);
  CHECK(r.kinetic_ratio_samples == n);
  CHECK(r.kinetic_ratio_peak == peak);
  CHECK(r.kinetic_ratio_mean == Approx(sum / static_cast<double>(n)).epsilon(1e-12));  // summed in the same order
}

TEST_CASE("a cracking ramp above guards.cracking_kinetic_ratio warns, naming the rate and the rate control",
          "[guards]") {
  const Engine e = testing::cracking_inclusion_engine(3e7);
  GuardSettings g;
  g.kinetic_strain_ratio = std::numeric_limits<double>::infinity();  // this guard alone
  StageEnd end;
  end.path = "stages[0].dilatometry";
  end.fix = "lower stages[0].dilatometry.dT_per_iteration_K";
  end.rate_control = "stages[0].dilatometry.rate_control";
  CHECK_FALSE(find(stage_end_warnings(e, g, end), "cracking_kinetic_ratio"));  // not a cracking ramp
  end.cracking_kinetic_ratio = 2 * g.cracking_kinetic_ratio;
  const std::vector<GuardWarning> w = stage_end_warnings(e, g, end);
  const GuardWarning* x = find(w, "cracking_kinetic_ratio");
  REQUIRE(x);
  CHECK(x->value == 2 * g.cracking_kinetic_ratio);
  CHECK(x->threshold == g.cracking_kinetic_ratio);
  CHECK_THAT(x->message, Catch::Contains("guards.cracking_kinetic_ratio") &&
                             Catch::Contains("lower stages[0].dilatometry.dT_per_iteration_K") &&
                             Catch::Contains("or set stages[0].dilatometry.rate_control"));
  end.cracking_kinetic_ratio = 0.5 * g.cracking_kinetic_ratio;
  CHECK_FALSE(find(stage_end_warnings(e, g, end), "cracking_kinetic_ratio"));
  end.cracking_kinetic_ratio = 1e3;
  g.cracking_kinetic_ratio = std::numeric_limits<double>::infinity();  // off
  CHECK_FALSE(find(stage_end_warnings(e, g, end), "cracking_kinetic_ratio"));
}
