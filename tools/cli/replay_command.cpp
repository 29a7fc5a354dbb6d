// `thermodem replay DIR [--threads T]`: from the oldest checkpoint in DIR/checkpoints, re-runs
// the recorded inputs (master_dt, input T and strains) of the history records that follow it
// and compares every recorded output, and the final state, bit for bit with
// DIR/checkpoints/final.h5. Exit 0 only if all match; 1 naming the first differing record
// and field; 2 for missing or unreadable checkpoints.
#include "cli/checkpoint_files.hpp"
#include "cli/commands.hpp"
#include "cli/run.hpp"
#include "checkpoints/checkpoint.hpp"
#include "stepper/stepper.hpp"

#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>
#include <iomanip>

namespace thermodem {
namespace {

namespace fs = std::filesystem;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string text(double v) {
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

// The first field in which two records differ ("" when none), with both values.
std::string first_difference(const dem::HistoryRecord& rec, const dem::HistoryRecord& rep) {
  const dem::StepperOutputs &a = rec.outputs, &b = rep.outputs;
  struct D { const char* name; double x, y; };
  const D doubles[] = {
      {"master_dt_s", rec.master_dt_s, rep.master_dt_s}, {"input_T_K", rec.input_T_K, rep.input_T_K},
      {"input_eps_xx", rec.input_eps[0], rep.input_eps[0]}, {"input_eps_yy", rec.input_eps[1], rep.input_eps[1]},
      {"input_eps_zz", rec.input_eps[2], rep.input_eps[2]}, {"master_time_s", a.master_time_s, b.master_time_s},
      {"T_K", a.T_K, b.T_K}, {"sigma_xx_Pa", a.sigma_Pa[0], b.sigma_Pa[0]}, {"sigma_yy_Pa", a.sigma_Pa[1], b.sigma_Pa[1]},
      {"sigma_zz_Pa", a.sigma_Pa[2], b.sigma_Pa[2]}, {"eps_xx", a.eps[0], b.eps[0]}, {"eps_yy", a.eps[1], b.eps[1]},
      {"eps_zz", a.eps[2], b.eps[2]}};
  for (int k = 0; k < 7; ++k) {  // inputs and time first, in file order
    const D& d = doubles[k];
    if (!same_bits(d.x, d.y)) return std::string(d.name) + ": recorded " + text(d.x) + ", replayed " + text(d.y);
  }
  if (a.iteration != b.iteration)
    return "iteration: recorded " + std::to_string(a.iteration) + ", replayed " + std::to_string(b.iteration);
  for (int k = 7; k < 13; ++k) {
    const D& d = doubles[k];
    if (!same_bits(d.x, d.y)) return std::string(d.name) + ": recorded " + text(d.x) + ", replayed " + text(d.y);
  }
  if (a.broken_bonds != b.broken_bonds)
    return "broken_bonds: recorded " + std::to_string(a.broken_bonds) + ", replayed " + std::to_string(b.broken_bonds);
  if (a.bonds != b.bonds) return "bonds: recorded " + std::to_string(a.bonds) + ", replayed " + std::to_string(b.bonds);
  return {};
}

// The numbered checkpoint with the smallest iteration in `dir`.
fs::path oldest_checkpoint(const fs::path& dir) {
  const auto numbered = numbered_checkpoints(dir);
  if (numbered.empty())
    throw dem::CheckpointError(dir.string() + ": no numbered checkpoint (<iteration>.h5) to replay from; run with "
                               "--checkpoint-every or --checkpoint-seconds");
  return numbered.begin()->second;
}

// Returns true when everything matches; prints the verdict.
bool replay(const fs::path& run_dir, int threads) {
  const fs::path dir = run_dir / "checkpoints";
  const fs::path start_file = oldest_checkpoint(dir), final_file = dir / "final.h5";
  const dem::Checkpoint start = dem::read_checkpoint(start_file);
  const dem::Checkpoint fin = dem::read_checkpoint(final_file);
  if (start.run.stage_index != fin.run.stage_index)
    throw dem::CheckpointError(start_file.string() + " is of stage " + std::to_string(start.run.stage_index) + " but " +
                               final_file.string() + " of stage " + std::to_string(fin.run.stage_index) +
                               "; replay checks one schedule stage");
  const auto& rec = fin.stepper.history;
  const std::size_t n0 = start.stepper.history.size();
  if (rec.size() < n0)
    throw dem::CheckpointError(final_file.string() + " records " + std::to_string(rec.size()) + " advances, fewer than " +
                               start_file.string() + " (" + std::to_string(n0) + ")");
  for (std::size_t k = 0; k < n0; ++k) {
    const std::string d = first_difference(rec[k], start.stepper.history[k]);
    if (!d.empty()) {
      std::printf("replay: record %zu differs between %s and %s: %s\n", k, final_file.string().c_str(),
                  start_file.string().c_str(), d.c_str());
      return false;
    }
  }
  dem::Stepper stepper(dem::Engine(start.engine, threads > 0 ? threads : 0), start.stepper);
  for (std::size_t k = n0; k < rec.size(); ++k) {
    stepper.set_temperature(rec[k].input_T_K);
    if (stepper.state().settings.boundary == dem::Boundary::imposed_strain) stepper.set_imposed_strain(rec[k].input_eps);
    stepper.advance(rec[k].master_dt_s);
    const std::string d = first_difference(rec[k], stepper.state().history[k]);
    if (!d.empty()) {
      std::printf("replay: record %zu (master time %s s) differs: %s\n", k, text(rec[k].outputs.master_time_s).c_str(),
                  d.c_str());
      return false;
    }
  }
  dem::Checkpoint replayed = fin;
  replayed.engine = stepper.engine().state();
  replayed.stepper = stepper.state();
  if (!same_physics(replayed, fin)) {
    std::printf("replay: all %zu records match, but the final state differs from %s\n", rec.size() - n0,
                final_file.string().c_str());
    return false;
  }
  std::printf("replay: %zu records (iterations %llu to %llu) from %s match %s bit for bit, final state included\n",
              rec.size() - n0, static_cast<unsigned long long>(start.engine.iteration),
              static_cast<unsigned long long>(fin.engine.iteration), start_file.filename().string().c_str(),
              final_file.filename().string().c_str());
  return true;
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "re-run a recorded run from its oldest checkpoint and verify it bit for bit");
  auto dir = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  cmd->add_option("dir", *dir, "run folder (with checkpoints/)")->required();
  cmd->add_option("--threads", *threads, "OpenMP threads (default: the checkpoint's setting)");
  cmd->callback([&exit_code, dir, threads] {
    bool ok = false;
    exit_code = guarded([&] { ok = replay(*dir, *threads); });
    if (exit_code == kExitOk && !ok) exit_code = kExitFailed;
  });
}

}  // namespace thermodem
