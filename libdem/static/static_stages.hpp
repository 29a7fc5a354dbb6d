// The dilatometry and the tensile test solved statically (a stage's `solver: static`): the
// runners of virtual_tests.hpp with their interface, their StageState and their results, each
// step() one static equilibrium (static_solver.hpp) instead of one iteration. The engine's
// iteration count does not move; its state after a step is the equilibrium, at rest.
#pragma once

#include "thermodem/static/static_solver.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <memory>

namespace dem {

// Whether `engine` can break a bond now: breaking on, and a material with a finite sigma_f.
bool can_break(const Engine& engine);

// The box strain now against the stage's start lengths.
Vec3 strain_now(const Engine& engine, const StageState& s);

// The first guess of an equilibrium at a temperature offset `ratio` times the present one:
// the motion since bonding (positions and rotations) scaled by it (the thermal response of a
// sample stress-free at bonding is linear in T - T0, whatever bonds are broken).
void scale_motion(Engine& engine, double ratio);

// A cooling (or heating) solved at a few of its ramp's increments: each fit's first and last
// increment inside its window, and the ramp's end; a fit's strains at the increments between
// two solved ones are linear in T between them (the elastic response is linear in dT to
// O(strain^2)), so each fit has the explicit stage's points. No relaxation: an equilibrium
// is relaxed. A sample that can break is solved to the increment before its first break
// (predicted statically, first_break_prediction()) in one step and continued by the explicit
// runner from there (StageState.step: the ramp's increments done, as the explicit runner's).
class StaticDilatometryRun {
 public:
  StaticDilatometryRun(Engine& engine, const DilatometryStage& stage, const StageState* from = nullptr,
                       LinearMethod method = default_linear_method());
  ~StaticDilatometryRun();
  bool done() const;
  const char* step();  // "dilatometry" (a static point, or the static prefix), or the explicit runner's
  const StageState& state() const;
  double fraction() const;
  DilatometryResult result() const;
  // The temperature [K] at which the first element reaches its threshold in the static
  // solution (0: none in the stage, or not computed: a sample that cannot break, or a run
  // resumed after the prefix).
  double first_break_prediction() const { return predicted_K_; }
  const StaticReport& last_report() const { return report_; }

 private:
  void solve_at(std::uint64_t k);
  void prefix();
  Engine& engine_;
  const DilatometryStage& stage_;
  std::uint64_t ramp_ = 0;
  bool breakable_ = false;
  std::vector<std::uint64_t> points_;  // the increments solved statically, ascending
  std::unique_ptr<StaticSolver> solver_;
  std::unique_ptr<DilatometryRun> explicit_;  // after the prefix
  StageState s_;
  double predicted_K_ = 0;
  StaticReport report_;
};

// A frozen tensile test (or one of a sample that cannot break) solved at two equal strain
// steps to max_strain: the x faces' x positions moved and held, the rest in equilibrium.
class StaticTensileRun {
 public:
  static constexpr int kPoints = 2;
  // Throws std::invalid_argument when the test could break bonds.
  StaticTensileRun(Engine& engine, const TensileStage& stage, const StageState* from = nullptr,
                   LinearMethod method = default_linear_method());
  ~StaticTensileRun();
  bool done() const { return s_.holding; }
  const char* step();  // "tensile"
  const StageState& state() const { return s_; }
  double fraction() const { return static_cast<double>(s_.step) / kPoints; }
  TensileResult finish();
  const StaticReport& last_report() const { return report_; }

 private:
  Engine& engine_;
  const TensileStage& stage_;
  std::unique_ptr<StaticSolver> solver_;
  StageState s_;
  StaticReport report_;
};

}  // namespace dem
