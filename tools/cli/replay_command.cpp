// `thermodem replay DIR [--threads T]`: re-runs a recorded run from its oldest numbered
// checkpoint to its end (into a scratch folder), and compares, bit for bit, every row it
// recomputes of history.csv (the stepper's recorded inputs and outputs) and of timeseries.csv
// with the run's, and the final state with DIR/checkpoints/final.h5; the recorded files must
// also be the ones the checkpoints describe (their lengths and checksums). Exit 0 only if all
// match; 1 naming the first differing record and field; 2 for missing or unreadable files.
#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/run.hpp"
#include "driver/run_folder.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

namespace thermodem {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream s(line);
  while (std::getline(s, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

// Compares the rows of a recorded CSV after its first `skip_bytes` with the rows a replay
// wrote (after its header). Returns an empty string when they match, else the first
// difference: "<what> <k> (<key>): <column>: recorded ..., replayed ...". `rows` gets the
// number of rows compared.
std::string compare_rows(const std::string& recorded, std::uint64_t skip_bytes, const std::string& replayed,
                         const char* what, int key_column, std::size_t& rows) {
  const std::vector<std::string> rec = lines_of(recorded), rep = lines_of(replayed);
  rows = 0;
  if (rec.empty() || rep.empty()) return rec.size() == rep.size() ? "" : std::string("one file is empty");
  const std::vector<std::string> header = split(rec[0]);
  // Lines before the checkpoint's position, the header at least (a history started later).
  const std::size_t first = std::max<std::size_t>(1, lines_of(recorded.substr(0, skip_bytes)).size());
  const std::size_t n_rec = rec.size() - first, n_rep = rep.size() - 1;
  for (std::size_t k = 0; k < std::min(n_rec, n_rep); ++k) {
    const std::string& a = rec[first + k];
    const std::string& b = rep[1 + k];
    if (a == b) {
      ++rows;
      continue;
    }
    const std::vector<std::string> fa = split(a), fb = split(b);
    const std::size_t index = first + k - 1;
    std::string key = key_column < static_cast<int>(fa.size()) ? header[key_column] + " " + fa[key_column] : "";
    for (std::size_t c = 0; c < std::max(fa.size(), fb.size()); ++c) {
      const std::string x = c < fa.size() ? fa[c] : "(none)", y = c < fb.size() ? fb[c] : "(none)";
      if (x != y)
        return std::string(what) + " " + std::to_string(index) + " (" + key + ") differs: " +
               (c < header.size() ? header[c] : "column " + std::to_string(c)) + ": recorded " + x + ", replayed " + y;
    }
  }
  if (n_rec != n_rep)
    return std::string(what) + "s: " + std::to_string(n_rec) + " recorded after the start checkpoint, " +
           std::to_string(n_rep) + " replayed";
  return {};
}

// Whether the first p.bytes of `text` are the ones position p describes.
bool matches(const std::string& text, const dem::StreamPosition& p) {
  return text.size() >= p.bytes && dem::fnv1a(text.data(), p.bytes) == p.checksum;
}

// The checkpoint `file` when it is of run `id` (any run when id is empty).
bool of_run(const dem::Checkpoint& c, const std::string& id) { return id.empty() || c.meta.run_id == id; }

bool replay(const fs::path& run_dir, int threads) {
  const fs::path dir = run_dir / "checkpoints", final_file = dir / "final.h5";
  const auto record = read_run_record(run_dir);
  const std::string id = record ? (*record)["run_id"].get<std::string>() : std::string();
  const dem::Checkpoint fin = dem::read_checkpoint(final_file);
  if (!of_run(fin, id))
    throw dem::CheckpointError(final_file.string() + " is of run " + fin.meta.run_id + ", not of this folder's run " + id);
  fs::path start_file;
  dem::Checkpoint start;
  for (const auto& [iteration, file] : numbered_checkpoints(dir)) {  // the oldest of this run
    dem::Checkpoint c = dem::read_checkpoint(file);
    if (!of_run(c, id)) continue;
    start_file = file;
    start = std::move(c);
    break;
  }
  if (start_file.empty())
    throw dem::CheckpointError(dir.string() + ": no numbered checkpoint (<iteration>.h5) of this run to replay from; "
                               "run with --checkpoint-every or --checkpoint-seconds");
  const std::string history = slurp(run_dir / "history.csv"), series = slurp(run_dir / "timeseries.csv");

  // The re-run, into a scratch folder, with the outputs starting at the start checkpoint.
  const fs::path scratch = fs::temp_directory_path() / ("thermodem-replay-" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  struct Cleanup {
    fs::path p;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } cleanup{scratch};
  RunOptions opt;
  opt.out_dir = scratch;
  opt.threads = threads;
  opt.quiet = true;
  opt.restore_outputs = false;
  std::printf("replay: from %s (iteration %llu) to %s (iteration %llu) ...\n", start_file.filename().c_str(),
              static_cast<unsigned long long>(start.engine.iteration), final_file.filename().c_str(),
              static_cast<unsigned long long>(fin.engine.iteration));
  std::fflush(stdout);
  resume_scenario(scenario_of(start, start_file), start, start_file, opt);

  std::size_t records = 0, rows = 0;
  std::string d = compare_rows(history, start.run.history.bytes, slurp(scratch / "history.csv"), "record", 3, records);
  if (d.empty()) d = compare_rows(series, start.run.timeseries.bytes, slurp(scratch / "timeseries.csv"), "time-series row", 0, rows);
  if (!d.empty()) {
    std::printf("replay: %s\n", d.c_str());
    return false;
  }
  for (const auto& [name, text, p, q] :
       {std::tuple{"history.csv", &history, start.run.history, fin.run.history},
        std::tuple{"timeseries.csv", &series, start.run.timeseries, fin.run.timeseries}}) {
    if (!matches(*text, p) || text->size() != q.bytes || !matches(*text, q)) {
      std::printf("replay: %s is not the file the checkpoints recorded (%s: %llu bytes, checksum; %s: %llu bytes): "
                  "altered or from another run\n",
                  name, start_file.filename().c_str(), static_cast<unsigned long long>(p.bytes),
                  final_file.filename().c_str(), static_cast<unsigned long long>(q.bytes));
      return false;
    }
  }
  dem::Checkpoint replayed = dem::read_checkpoint(scratch / "checkpoints" / "final.h5");
  replayed.run.timeseries = fin.run.timeseries;  // (the scratch files started at the checkpoint)
  replayed.run.history = fin.run.history;
  if (!same_physics(replayed, fin)) {
    std::printf("replay: all %zu records and %zu time-series rows match, but the final state differs from %s\n",
                records, rows, final_file.string().c_str());
    return false;
  }
  std::printf("replay: %zu records and %zu time-series rows (iterations %llu to %llu) from %s match bit for bit, "
              "final state included\n",
              records, rows, static_cast<unsigned long long>(start.engine.iteration),
              static_cast<unsigned long long>(fin.engine.iteration), start_file.filename().string().c_str());
  return true;
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "re-run a recorded run from its oldest checkpoint and verify it bit for bit");
  auto dir = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  cmd->add_option("dir", *dir, "run folder (with checkpoints/)")->required();
  add_threads_option(*cmd, *threads, "the checkpoint's setting");
  cmd->callback([&exit_code, dir, threads] {
    bool ok = false;
    exit_code = guarded([&] { ok = replay(*dir, *threads); });
    if (exit_code == kExitOk && !ok) exit_code = kExitFailed;
  });
}

}  // namespace thermodem
