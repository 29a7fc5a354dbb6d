// ParaView snapshots of a run: DIR/snapshots/snapshot_<iteration>.vtu (VTK XML unstructured
// grid, raw binary appended data) and the collection DIR/snapshots.pvd that ParaView opens as
// one time series (time = the iteration's physical time [s]). Points are the element centres
// with radius [m], phase, displacement since bonding [m], velocity [m/s] and the
// number of broken bonds per element; cells are the bonds as lines with broken (0/1), type
// (0 matrix, 1 inclusion, 2 interface) and the axial force [N] (tension positive).
// Show the elements with the Point Gaussian representation scaled by `radius`; the cracks with
// a Threshold on `broken`.
#pragma once

#include "engine/engine.hpp"

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace thermodem {

class Snapshots {
 public:
  // every == 0: no snapshots.
  Snapshots(const std::filesystem::path& run_dir, std::size_t every);

  bool enabled() const { return every_ > 0; }
  // Writes a snapshot when one is due (the first call, then `every` iterations after the
  // last one), or when `force`; never twice for one iteration.
  void maybe_write(const dem::Engine& engine, bool force = false);
  // Rewrites snapshots.pvd (atomically) listing the snapshots written so far.
  void write_collection() const;
  // A resumed run at `iteration` (time step dt_s): continues the snapshots of the run folder
  // `from_dir` up to that iteration (in place: those after it are removed; another folder:
  // they are linked or copied here), as if this object had written them.
  void restore(const std::filesystem::path& from_dir, std::uint64_t iteration, double dt_s);

 private:
  void write(const dem::Engine& engine);

  std::filesystem::path dir_, pvd_;
  std::size_t every_;
  std::uint64_t last_ = std::numeric_limits<std::uint64_t>::max();
  struct Entry {
    double time_s;
    std::string file;
  };
  std::vector<Entry> written_;
};

}  // namespace thermodem
