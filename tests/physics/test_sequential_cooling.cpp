// The sequential cooling (`solver: sequential`, libdem/static/sequential_cooling.hpp): its first
// event where the static prefix predicts the first break, no element left over threshold before
// an event, the same bits after a resume and on two threads.
#include "support/engine_compare.hpp"
#include "support/lattice.hpp"
#include "thermodem/static/sequential_cooling.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/static/static_stages.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace dem;

namespace {

// An n^3 lattice of spacing 1e-4 m, glass (breaking at 5 MPa) around an inclusion core (the
// elements more than n/3 spacings from every face) four times stiffer with alpha 2e-6 /K, at
// its bonding temperature 723.15 K: a cooling cracks the glass around the core.
Engine lattice_engine(int n, int threads) {
  constexpr double a = 1e-4;
  SampleGeometry g = testing::cubic_lattice(n, a);
  const double lo = (n / 3) * a, hi = (n - 1 - n / 3) * a;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const Vec3& x = g.position[k];
    if ((x.array() >= lo - 1e-3 * a).all() && (x.array() <= hi + 1e-3 * a).all()) g.phase[k] = Phase::inclusion;
  }
  Material matrix = testing::glass();
  matrix.sigma_f_mu_Pa = 5e6;
  Material inclusion = testing::glass();
  inclusion.name = "inclusion";
  inclusion.E_mu_Pa *= 4;
  inclusion.alpha_mu_per_K = 2e-6;
  EngineSettings s;
  s.threads = threads;
  s.reference_temperature_K = 723.15;
  Engine e(g, {matrix, inclusion}, s);
  e.pin_threads(threads);
  e.set_temperature(723.15);
  return e;
}

DilatometryStage cooling(double delta_T_K) {
  DilatometryStage d;
  d.delta_T_K = delta_T_K;
  d.dT_per_iteration_K = 0.05;
  d.solver = StageSolver::sequential;
  d.fits = {{"alpha_per_K", 723.15, 723.15 + delta_T_K}};
  return d;
}

void check_same_stage(const StageState& a, const StageState& b) {
  CHECK(a.step == b.step);
  CHECK(a.first_break_T_K == b.first_break_T_K);
  REQUIRE(a.fits.size() == b.fits.size());
  for (std::size_t f = 0; f < a.fits.size(); ++f) {
    CHECK(a.fits[f].n == b.fits[f].n);
    CHECK(std::memcmp(&a.fits[f].sxy, &b.fits[f].sxy, sizeof(Vec3)) == 0);
    CHECK(std::memcmp(&a.fits[f].sy, &b.fits[f].sy, sizeof(Vec3)) == 0);
  }
}

}  // namespace

TEST_CASE("the sequential cooling's first event is at the static prefix's predicted first break", "[static][sequential]") {
  const DilatometryStage stage = cooling(-300);
  Engine prefix_engine = lattice_engine(6, 1);
  DilatometryStage prefix_stage = stage;
  prefix_stage.solver = StageSolver::static_equilibrium;
  StaticDilatometryRun prefix(prefix_engine, prefix_stage);
  prefix.step();
  const double predicted = prefix.first_break_prediction();
  REQUIRE(predicted > 0);

  Engine engine = lattice_engine(6, 1);
  SequentialDilatometryRun run(engine, stage);
  run.step();
  const double T = run.last_event().T_K;
  REQUIRE(T > 0);
  CHECK(engine.broken_bonds() > 0);
  CHECK(run.state().first_break_T_K == T);
  // The prefix's secant stops at a change below 1e-3 of a ramp increment; the event lies within
  // kWindow of its ratio past the threshold, so within kWindow |T - T0| past the exact temperature.
  const double tolerance = 1e-3 * stage.dT_per_iteration_K + SequentialDilatometryRun::kWindow * std::fabs(T - 723.15);
  CHECK(std::fabs(T - predicted) <= tolerance);
  // The break is the explicit rule's at that temperature: its log's temperature is the event's.
  CHECK(engine.break_log().front().temperature_K == T);
}

TEST_CASE("no element that can break is over its threshold before each event of a sequential cooling",
          "[static][sequential]") {
  Engine engine = lattice_engine(6, 1);
  const DilatometryStage stage = cooling(-160);  // the first break at about 578 K, then a few events
  SequentialDilatometryRun run(engine, stage);
  int events = 0;
  double T_before = engine.temperature();
  while (!run.done()) {
    const EngineState before = engine.state();
    run.step();
    const SequentialDilatometryRun::Event& ev = run.last_event();
    if (ev.T_K == 0) break;  // the stage's end
    ++events;
    INFO("event " << events << " at " << ev.T_K << " K, after " << T_before << " K");
    // At the event the critical element is at its threshold, to the window the run accepts.
    CHECK(ev.ratio_at >= 1.0);
    CHECK(ev.ratio_at <= 1.0 + SequentialDilatometryRun::kWindow);
    CHECK(ev.broken > 0);
    // Just before the event (a thousandth of the step back), with the broken set before it,
    // every element that could break is below its threshold: none was passed over.
    Engine check(before);
    const std::vector<bool> over_before = [&] {
      check.refresh_forces();
      std::vector<bool> v(check.elements().size());
      for (std::size_t e = 0; e < v.size(); ++e) v[e] = check.threshold_ratio(static_cast<Index>(e)) >= 1.0;
      return v;
    }();
    StaticSolver solver(check, default_linear_method(), {}, true, true);
    solver.hold_fragments(check);
    check.set_temperature(ev.T_K - 1e-3 * (ev.T_K - T_before));
    solver.equilibrate(check);
    double worst = 0;
    for (std::size_t e = 0; e < over_before.size(); ++e)
      if (!over_before[e]) worst = std::max(worst, check.threshold_ratio(static_cast<Index>(e)));
    CHECK(worst < 1.0);
    // After the cascade nothing is left that the rule would break.
    Engine after(engine.state());
    after.refresh_forces();
    CHECK(after.apply_failure() == 0);
    T_before = ev.T_K;
  }
  CHECK(events >= 2);
  CHECK(run.state().step == ramp_increments(stage, 723.15));
  const DilatometryResult r = run.result();
  CHECK(r.broken_end == engine.broken_bonds());
  CHECK(r.fits.at(0).points == ramp_increments(stage, 723.15));
}

TEST_CASE("a sequential cooling resumed mid-stage continues bit for bit, on one and two threads", "[static][sequential]") {
  const DilatometryStage stage = cooling(-200);
  constexpr int kFirst = 2, kMore = 2;  // steps before the checkpoint (the first goes to the first event), and after
  Engine reference = lattice_engine(11, 1);
  SequentialDilatometryRun whole(reference, stage);
  EngineState mid;
  StageState mid_stage;
  for (int k = 0; k < kFirst + kMore && !whole.done(); ++k) {
    if (k == kFirst) mid = reference.state(), mid_stage = whole.state();
    whole.step();
  }
  // The checkpoint lies after some breaks, and more follow it.
  const auto broken_mid = static_cast<std::size_t>(std::count(mid.bonds.broken.begin(), mid.bonds.broken.end(), 1));
  REQUIRE(mid_stage.step > 0);
  REQUIRE(broken_mid > 0);
  REQUIRE(reference.broken_bonds() > broken_mid);
  for (const int threads : {1, 2}) {
    INFO("threads " << threads);
    Engine resumed(mid, threads);
    resumed.pin_threads(threads);
    SequentialDilatometryRun rest(resumed, stage, &mid_stage);
    for (int k = 0; k < kMore && !rest.done(); ++k) rest.step();
    testing::check_same_state(reference, resumed);
    check_same_stage(whole.state(), rest.state());
  }
}

TEST_CASE("solver sequential is a cooling's: elsewhere, misspelt or with a rate control it is refused naming the key",
          "[static][sequential][scenario]") {
  using Catch::Matchers::Contains;
  const std::string head = R"(name: seq
sample:
  build: {elements: 400, box_side_m: 0.752e-3, solid_fraction: 0.55}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 1.0e7}
temperature: {initial_K: 333.15}
stages:
)";
  const std::string cooling = "  - dilatometry: {delta_T_K: -40, dT_per_iteration_K: 0.01, solver: sequential}\n";
  const Scenario s = parse_scenario(head + cooling, "seq.yaml", ".");
  CHECK(std::get<DilatometryStage>(s.stages.at(0)).solver == StageSolver::sequential);
  CHECK_THROWS_WITH(parse_scenario(head + cooling + "  - tensile: {displacement_per_iteration_m: 1.0e-11, "
                                                    "max_strain: 1.0e-4, solver: sequential}\n", "seq.yaml", "."),
                    Contains("seq.yaml") && Contains("tensile.solver") && Contains("explicit") && Contains("static"));
  CHECK_THROWS_WITH(parse_scenario(head + "  - dilatometry: {delta_T_K: -40, dT_per_iteration_K: 0.01, solver: sequentail}\n",
                                   "seq.yaml", "."),
                    Contains("dilatometry.solver") && Contains("sequentail") && Contains("sequential"));
  CHECK_THROWS_WITH(parse_scenario(head + "  - dilatometry: {delta_T_K: -40, dT_per_iteration_K: 0.01, solver: sequential, "
                                          "rate_control: {kinetic_ratio: 0.01}}\n", "seq.yaml", "."),
                    Contains("rate_control") && Contains("sequential"));
}
