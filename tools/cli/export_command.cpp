// `thermodem export CHECKPOINT|RUN_DIR --out FILE.vtu`: a checkpoint (given, or the newest
// complete one of a run folder) as a ParaView snapshot, in the form of a run's snapshots.
#include "cli/commands.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/snapshots.hpp"

#include <cstdio>
#include <stdexcept>

namespace thermodem {

void add_export_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("export", "write a checkpoint as a ParaView snapshot (.vtu)");
  auto checkpoint = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(1);
  cmd->add_option("checkpoint", *checkpoint,
                  "checkpoint file, or a run folder DIR: its newest complete checkpoint")
      ->required();
  cmd->add_option("--out", *out, "the .vtu file to write")->required();
  cmd->add_option("--threads", *threads, "OpenMP threads evaluating the bond forces (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->callback([&exit_code, checkpoint, out, threads] {
    exit_code = guarded([&] {
      const std::filesystem::path file(*out);
      if (file.extension() != ".vtu")
        throw std::invalid_argument("--out must name a .vtu file (VTK XML unstructured grid), got '" + *out + "'");
      FoundCheckpoint found = find_checkpoint(*checkpoint);
      const dem::Engine engine(std::move(found.checkpoint.engine), *threads);
      if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
      write_vtu(engine, file);
      std::printf("%s: %zu elements, %zu bonds, %zu broken, T = %.6g K, iteration %llu (from %s)\n",
                  file.c_str(), engine.elements().size(), engine.bonds().size(), engine.broken_bonds(),
                  engine.temperature(), static_cast<unsigned long long>(engine.iteration()), found.file.c_str());
    });
  });
}

}  // namespace thermodem
