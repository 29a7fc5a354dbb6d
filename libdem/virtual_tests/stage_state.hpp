// The running stage's own state between two iterations (DESIGN §4: "the running stage's own
// state"), as plain values: what a stage runner (virtual_tests.hpp) needs to continue bit for
// bit from a checkpoint. Sums are kept as the exact doubles the runner accumulated, never
// recomputed. Fields a stage kind does not use keep their defaults.
#pragma once

#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/core/types.hpp"

#include <cstdint>
#include <vector>

namespace dem {

// What runs: nothing (between stages: the next stage starts afresh), or a stage of a kind.
enum class StageKind : std::uint8_t { none = 0, dilatometry = 1, tensile = 2, relax = 3, schedule = 4, thermal = 5 };
inline constexpr unsigned kStageKindCount = 6;
const char* stage_kind_name(StageKind k);

// Running sums of a least-squares line of three series y against one x.
struct FitSums {
  std::uint64_t n = 0;
  double sx = 0, sxx = 0;
  Vec3 sy = Vec3::Zero(), sxy = Vec3::Zero();
  void add(double x, const Vec3& y) {
    ++n;
    sx += x;
    sxx += x * x;
    sy += y;
    sxy += x * y;
  }
  // The three slopes (zero when fewer than two distinct x).
  Vec3 slope() const {
    const double det = static_cast<double>(n) * sxx - sx * sx;
    return det > 0 ? Vec3((static_cast<double>(n) * sxy - sx * sy) / det) : Vec3::Zero();
  }
};

struct StageState {
  StageKind kind = StageKind::none;
  std::uint64_t step = 0;             // iterations done in the stage (schedule: advances)
  std::uint64_t first_iteration = 0;  // the engine's iteration at the stage start
  double T_start_K = 0;               // temperature at the stage start [K]
  Vec3 length_start = Vec3::Zero();   // box lengths at the stage start [m]: the strain reference
  std::uint64_t broken_start = 0;     // broken bonds at the stage start

  // Least-squares sums: dilatometry, one per fit of the stage (strain against T); tensile, one
  // (sigma_xx against eps_xx over the loading up to the failure).
  std::vector<FitSums> fits;

  // dilatometry
  double first_break_T_K = 0;  // temperature of the stage's first break; 0: none yet
  // dilatometry with rate control (DilatometryStage::control)
  std::uint64_t ramp_end_step = 0;  // the step that ended the ramp; 0: the ramp runs
  std::uint64_t ramp_grid = 0;      // multiples of dT_per_iteration_K passed (one fit point each)
  double ramp_energy_J = -1;        // the elastic energy U as last evaluated [J]; < 0: not yet
  std::uint64_t slow_steps = 0;     // ramp iterations below dT_per_iteration_K
  // K / U over the ramp after the first break (core/temperature_ramp.hpp).
  KineticRatioStats kinetic_ratio;

  // tensile
  bool holding = false;          // the loading is over, the hold runs
  std::uint64_t hold_step = 0;   // hold iterations done
  bool breaking_before = true;   // the engine's breaking flag before a frozen test
  Vec3 eps = Vec3::Zero();       // strain after the last iteration, relative to length_start
  Vec3 eps_peak = Vec3::Zero();  // strain at the stress peak
  double peak_Pa = 0;            // highest sigma_xx so far
  bool failed = false;           // the stress drop was seen
  double sigma_f_M_Pa = 0, strain_at_peak = 0;  // at the drop

  // schedule
  double master_time_s = 0;             // the schedule's master time reached
  double T_min_K = 0, T_max_K = 0;      // the temperature range reached in the stage (advance ends)
  std::uint64_t records_start = 0;      // the stepper's history records at the stage start

  // thermal (step: thermal steps done; T_min_K, T_max_K: the field's range reached;
  // breaking_before: the engine's breaking flag before a frozen stage)
  double first_break_time_s = -1;       // the stage's time of its first break [s]; < 0: none yet
};

}  // namespace dem
