// ParaView snapshots of a run, all in DIR/snapshots/: snapshot_<iteration>.vtu (VTK XML
// unstructured grid, raw binary appended data), listed in collections ParaView opens as time
// series (beside them, naming them by file name): snapshots.pvd, whose time value is the
// snapshot's temperature T [K], over the run's last leg of falling or rising temperature (the
// latest snapshot at each temperature: a stage at constant temperature shows its last state);
// snapshots_leg<k>.pvd the same for each leg k = 1, 2, ... when the temperature turned
// (thermal cycles); and snapshots_by_iteration.pvd, every snapshot in run order with the
// iteration as its time value (tensile stages, cycles in one series). Points are the element
// centres with radius [m], phase, displacement since bonding [m], velocity [m/s] and the
// number of broken bonds per element; cells are the bonds as lines with broken (0/1), type (0
// matrix, 1 inclusion, 2 interface), the axial force [N] (tension positive), and for a broken
// bond the temperature [K] and iteration at which it broke (NaN and -1 for an intact one).
// Field data: T_K, iteration, time_s (DEM time), broken_bonds_total. Show the elements with
// the Point Gaussian representation scaled by `radius`; the cracks with a Threshold on
// `broken`, coloured by `break_T_K`. `thermodem export` writes a checkpoint in the same form.
#pragma once

#include "thermodem/engine/engine.hpp"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace thermodem {

// One snapshot of `engine` in the form above, written atomically to `file`.
void write_vtu(const dem::Engine& engine, const std::filesystem::path& file);

class Snapshots {
 public:
  // every == 0: no snapshots.
  Snapshots(const std::filesystem::path& run_dir, std::size_t every);

  bool enabled() const { return every_ > 0; }
  // Writes a snapshot when one is due (the first call, then `every` iterations after the
  // last one), or when `force`; never twice for one iteration.
  void maybe_write(const dem::Engine& engine, bool force = false);
  // Rewrites the collections (atomically) listing the snapshots written so far.
  void write_collection() const;
  // A resumed run at `iteration`: continues the snapshots of the run folder
  // `from_dir` up to that iteration (in place: those after it are removed; another folder:
  // they are linked or copied here), as if this object had written them.
  void restore(const std::filesystem::path& from_dir, std::uint64_t iteration);

 private:
  std::filesystem::path dir_;  // DIR/snapshots
  std::size_t every_;
  std::uint64_t last_ = std::numeric_limits<std::uint64_t>::max();
  struct Entry {
    double T_K;
    std::uint64_t iteration;
    std::string file;  // in DIR/snapshots, beside the collections
  };
  std::vector<Entry> written_;
};

}  // namespace thermodem
