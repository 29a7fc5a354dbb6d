#include "cli/checkpoint_files.hpp"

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

std::size_t remove_stale_temporaries(const fs::path& folder) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".h5.tmp-") == std::string::npos) continue;
    std::error_code rm;
    if (fs::remove(e.path(), rm)) ++removed;
  }
  return removed;
}

FoundCheckpoint find_checkpoint(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return {path, dem::read_checkpoint(path)};
  const fs::path folder = fs::is_directory(path / "checkpoints", ec) ? path / "checkpoints" : path;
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
      const bool newer = !best || c.engine.iteration > best->checkpoint.engine.iteration ||
                         (is_final && c.engine.iteration == best->checkpoint.engine.iteration);
      if (newer) best = FoundCheckpoint{*it, std::move(c)};
    } catch (const dem::CheckpointError& e) {
      std::fprintf(stderr, "warning: skipping %s\n", e.what());
    }
  }
  if (!best)
    throw dem::CheckpointError(folder.string() + ": no readable checkpoint (expected <iteration>.h5 or final.h5)");
  return std::move(*best);
}

}  // namespace thermodem
