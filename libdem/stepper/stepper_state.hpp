// The co-simulation face's own state (DESIGN §2): master time, inputs, settings, reference
// lengths, and the digest of the recorded history of inputs and outputs. With EngineState it
// is the checkpoint model.
#pragma once

#include "core/fnv1a.hpp"
#include "core/types.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace dem {

// How the faces are held: free (traction-free), or imposed macroscopic strains.
enum class Boundary : std::uint8_t { free = 0, imposed_strain = 1 };

struct StepperSettings {
  double max_dT_per_iteration_K = 0.05;   // ramp limit (the paper's 1/20 K per iteration)
  double relax_kinetic_ratio = 1e-6;      // relax until kinetic / elastic energy falls below
  std::uint64_t relax_max_iterations = 2000;  // cap on relaxation iterations per advance()
  Boundary boundary = Boundary::free;
};

// Outputs of the stepper after an advance (units in the names).
struct StepperOutputs {
  double master_time_s = 0;
  std::uint64_t iteration = 0;
  double T_K = 0;
  double sigma_Pa[3] = {0, 0, 0};   // sigma_xx, sigma_yy, sigma_zz from the face forces
  double eps[3] = {0, 0, 0};        // eps_xx, eps_yy, eps_zz from the box lengths, vs reference
  std::uint64_t broken_bonds = 0;
  std::uint64_t bonds = 0;
};

// One advance() as recorded: the input it was given and the outputs after it.
struct HistoryRecord {
  double master_dt_s = 0;
  double input_T_K = 0;
  double input_eps[3] = {0, 0, 0};
  StepperOutputs outputs;
};

// The recorded history as a digest of bounded size: how many advances it holds and an FNV-1a
// 64 checksum of them, each record folded in as its 16 values (HistoryRecord's fields in
// order: master_dt_s, input_T_K, input_eps[3], then the outputs' master_time_s, iteration,
// T_K, sigma_Pa[3], eps[3], broken_bonds, bonds) as 8-byte little-endian words. The records
// themselves go to whoever keeps them (Stepper::last_record(); the CLI's history.csv), and
// the digest tells whether a kept history is the one this state went through.
struct HistoryDigest {
  std::uint64_t records = 0;
  std::uint64_t checksum = kFnvOffset;
};
// The digest with one more record.
HistoryDigest extended(const HistoryDigest& d, const HistoryRecord& r);

struct StepperState {
  StepperSettings settings;
  double master_time_s = 0;
  double input_T_K = 0;
  double input_eps[3] = {0, 0, 0};  // imposed strains (Boundary::imposed_strain)
  Vec3 reference_length = Vec3::Zero();  // box lengths of the reference state [m]
  HistoryDigest history;
};

}  // namespace dem
