// A cooling (or heating) of a sample that can break, solved as a sequence of static equilibria
// (a stage's `solver: sequential`; docs/static-damage.md): the quasi-static limit of the paper's
// failure rule, with no loading rate at all, as sequentially linear lattice models compute it.
//
// For a fixed set of broken bonds the network is linear elastic with every load proportional to
// T - T0 (each beam's free length l0 alpha dT; the sample is stress-free at bonding), so between
// break events each element's threshold ratio r_e (Engine::threshold_ratio(), what eq. 14 tests)
// scales with T - T0, and the next element reaches 1 at T0 + (T - T0) / max r_e. Each step():
//  1. from the equilibrium at the current T, the next event's temperature from that scaling;
//     the sample brought there (scale_motion() and an equilibrium) and the temperature corrected
//     by secant steps on the critical element's ratio until the largest ratio is in
//     [1, 1 + kWindow] (the ratio is linear in T - T0 to O(strain));
//  2. the paper's rule applied there (Engine::apply_failure(): every element at or over its
//     threshold breaks its tensile half, as one explicit iteration breaks them), then the
//     cascade: re-equilibrate at the same T, and again while elements are over threshold, all of
//     them at once per re-solve;
//  3. the fits' samples at the ramp's increments passed, linear in T between the equilibrium
//     after the previous cascade and the one just before this event (the same broken set: exact
//     to O(strain^2)).
// An element over threshold whose tensile half has no intact bond left breaks nothing (so in an
// explicit run); it ends a cascade and takes no part in predicting the next event.
// After the last event, one equilibrium at the stage's end. No relaxation: an equilibrium is
// relaxed. The solver is set up once from the sample as bonded (StaticSolver's all_bonds, a
// function of nothing a run changes), the loose pieces held as they appear
// (StaticSolver::hold_fragments(), a function of the broken set): a resumed stage has the same
// solver and continues bit for bit. The engine's iteration count does not move.
#pragma once

#include "thermodem/static/static_solver.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <memory>
#include <vector>

namespace dem {

class SequentialDilatometryRun {
 public:
  // The largest ratio an event's equilibrium may reach: 1 + kWindow (its temperature then
  // within kWindow |T - T0| of the exact one).
  static constexpr double kWindow = 1e-6;
  // Throws std::invalid_argument for a failure rule other than the paper's, a rate control or
  // a sample that cannot break.
  SequentialDilatometryRun(Engine& engine, const DilatometryStage& stage, const StageState* from = nullptr,
                           LinearMethod method = default_linear_method());
  ~SequentialDilatometryRun();
  bool done() const { return s_.step >= ramp_; }
  const char* step();  // "dilatometry": to the next break event and through its cascade, or to the stage's end
  const StageState& state() const { return s_; }
  double fraction() const { return static_cast<double>(s_.step) / static_cast<double>(ramp_); }
  DilatometryResult result() const { return dilatometry_result(engine_, stage_, s_); }

  // The last step's event: its temperature, the largest threshold ratio of the elements that
  // could break in the equilibrium there before the break (in [1, 1 + kWindow]), and after the
  // cascade; T_K = 0 when the step had no event (the stage's end).
  struct Event {
    double T_K = 0;
    double ratio_at = 0;
    double ratio_after = 0;
    std::size_t broken = 0;  // bonds broken by it, its cascade included
    int rounds = 0;          // re-solves of its cascade
  };
  const Event& last_event() const { return event_; }
  // This process's work in the stage (not state: a resumed run counts from the resume).
  struct Counts {
    std::size_t events = 0, cascade_rounds = 0, solves = 0, newton = 0, stuck = 0;
  };
  const Counts& counts() const { return counts_; }
  const StaticSolver& solver() const { return *solver_; }

 private:
  struct Ratios;
  void equilibrate_at(double T);
  Ratios ratios(const std::vector<bool>& live) const;
  void cascade();
  // The fits' samples at the increments after s_.step whose temperature has not reached T_b
  // (all of them to the ramp's end when `to_end`), linear in T from (T_a, eps_a) to (T_b, eps_b).
  void sample(double T_a, const Vec3& eps_a, double T_b, const Vec3& eps_b, bool to_end);
  Engine& engine_;
  const DilatometryStage& stage_;
  std::uint64_t ramp_ = 0;
  std::unique_ptr<StaticSolver> solver_;
  StageState s_;
  Event event_;
  Counts counts_;
};

}  // namespace dem
