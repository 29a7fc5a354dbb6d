#include "driver/checkpoint_files.hpp"

#include "driver/run_folder.hpp"

#include <cstdio>
#include <optional>
#include <system_error>

namespace thermodem {

namespace fs = std::filesystem;

std::map<std::uint64_t, fs::path> numbered_checkpoints(const fs::path& folder) {
  std::map<std::uint64_t, fs::path> numbered;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() != ".h5" || stem.empty() || stem.size() > 19 ||
        stem.find_first_not_of("0123456789") != std::string::npos)
      continue;
    numbered[std::stoull(stem)] = e.path();
  }
  return numbered;
}

FoundCheckpoint find_checkpoint(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return {path, dem::read_checkpoint(path)};
  const bool run_dir = fs::is_directory(path / "checkpoints", ec);
  const fs::path folder = run_dir ? path / "checkpoints" : path;
  const auto record = read_run_record(run_dir ? path : path.parent_path());
  const std::string id = record ? (*record)["run_id"].get<std::string>() : std::string();
  std::vector<fs::path> candidates;
  for (const auto& [iteration, file] : numbered_checkpoints(folder)) candidates.push_back(file);
  if (fs::exists(folder / "final.h5", ec)) candidates.push_back(folder / "final.h5");
  std::optional<FoundCheckpoint> best;
  // Newest first by name, so a long run reads few files: a numbered file's name is its
  // iteration; final.h5 is read whatever its iteration.
  for (auto it = candidates.rbegin(); it != candidates.rend(); ++it) {
    const bool is_final = it->filename() == "final.h5";
    if (best && !is_final && std::stoull(it->stem().string()) < best->checkpoint.engine.iteration) break;
    try {
      dem::Checkpoint c = dem::read_checkpoint(*it);
      if (!id.empty() && c.meta.run_id != id) {
        std::fprintf(stderr, "warning: skipping %s: a checkpoint of run %s, not of this folder's run %s\n",
                     it->c_str(), c.meta.run_id.c_str(), id.c_str());
        continue;
      }
      const bool newer = !best || c.engine.iteration > best->checkpoint.engine.iteration ||
                         (is_final && c.engine.iteration == best->checkpoint.engine.iteration);
      if (newer) best = FoundCheckpoint{*it, std::move(c)};
    } catch (const dem::CheckpointError& e) {
      std::fprintf(stderr, "warning: skipping %s\n", e.what());
    }
  }
  if (!best)
    throw dem::CheckpointError(folder.string() + ": no readable checkpoint" + (id.empty() ? "" : " of run " + id) +
                               " (expected <iteration>.h5 or final.h5)");
  return std::move(*best);
}

}  // namespace thermodem
