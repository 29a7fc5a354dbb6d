// A run folder another version of thermodem wrote, continued by this one: an older binary's
// timeseries.csv lacks a column this version writes (dissipated_crack_area_density), so its rows
// cannot be continued. `resume` refuses it before any iteration (exit 2, the file, both headers,
// the column and the remedies named, nothing in the folder changed); a sweep fails that run at
// once with the same reason and, with --force, runs it again from scratch.
#include "support/cli.hpp"
#include "support/sweep.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const char* const kColumn = "dissipated_crack_area_density [1/m]";

// Relaxing 400 elements for 3000 iterations, a checkpoint every 1000.
const char* kRelax = R"(name: relax
seed: 3
sample:
  build: {elements: 400, box_side_m: 0.752e-3, solid_fraction: 0.55}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 2.0e8}
integrator: {local_damping: 0.3}
stages:
  - relax: {iterations: 3000}
output: {every_iterations: 100}
)";

// The comma-separated fields of a line, empty ones included.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> f{""};
  for (const char c : line)
    if (c == ',') f.emplace_back();
    else f.back() += c;
  return f;
}

// `csv` as an older binary wrote it: without the column kColumn, in its header and every row.
std::string without_column(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::string line, out;
  std::getline(in, line);
  const std::vector<std::string> header = fields_of(line);
  const auto drop = static_cast<std::size_t>(std::find(header.begin(), header.end(), kColumn) - header.begin());
  REQUIRE(drop < header.size());
  in.seekg(0);
  while (std::getline(in, line)) {
    const std::vector<std::string> f = fields_of(line);
    REQUIRE(f.size() == header.size());
    for (std::size_t k = 0; k < f.size(); ++k)
      if (k != drop) out += (k == 0 || (k == 1 && drop == 0) ? "" : ",") + f[k];
    out += "\n";
  }
  return out;
}

// Every file under `dir` with its bytes: what "nothing changed" compares.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return m;
}

// The files of `dir` added, removed or changed since `before` was taken.
std::vector<std::string> changed_since(const std::map<std::string, std::string>& before, const fs::path& dir) {
  const std::map<std::string, std::string> now = contents(dir);
  std::vector<std::string> changed;
  for (const auto& [name, bytes] : now)
    if (!before.count(name) || before.at(name) != bytes) changed.push_back(name);
  for (const auto& [name, bytes] : before)
    if (!now.count(name)) changed.push_back(name);
  return changed;
}

// The run folder `run` made as an older binary would have: its timeseries without kColumn and
// each checkpoint's recorded position in it moved to the same rows (so that the rows restore).
void make_old(const fs::path& run) {
  const fs::path csv = run / "timeseries.csv";
  const std::string before = slurp(csv), after = without_column(csv);
  write_text(csv, after);
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) {
    dem::Checkpoint c = dem::read_checkpoint(e.path());
    const auto lines = std::count(before.begin(), before.begin() + static_cast<long>(c.run.timeseries.bytes), '\n');
    std::size_t bytes = 0;
    for (long n = 0; n < lines; ++n) bytes = after.find('\n', bytes) + 1;
    c.run.timeseries = {bytes, dem::fnv1a(after.data(), bytes)};
    dem::write_checkpoint(c, e.path());
  }
}

}  // namespace

TEST_CASE("resume refuses a run folder whose timeseries.csv another version wrote, before any iteration, "
          "changing nothing", "[cli][resume]") {
  const fs::path dir = scratch_dir("resume-version");
  write_text(dir / "relax.yaml", kRelax);
  const CliResult first = run_cli("run relax.yaml --out a --checkpoint-every 1000 --keep 10 --threads 1 --quiet", dir);
  INFO(first.out << first.err);
  REQUIRE(first.exit_code == 0);
  // Killed after its checkpoint at iteration 1000: what followed it is gone.
  fs::remove(dir / "a" / "summary.json");
  for (const auto& e : fs::directory_iterator(dir / "a" / "checkpoints"))
    if (e.path().filename() != "1000.h5") fs::remove(e.path());
  make_old(dir / "a");
  const std::string written = slurp(dir / "a" / "timeseries.csv");
  const std::string old_header = written.substr(0, written.find('\n'));
  REQUIRE_THAT(old_header, !Contains(kColumn));
  const auto before = contents(dir / "a");

  for (const char* out : {"a", "b"}) {  // in place, and into another folder
    INFO("--out " << out);
    const CliResult r = run_cli(std::string("resume a --out ") + out + " --threads 1", dir);
    INFO(r.out << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("thermodem: error: " + (dir / "a" / "timeseries.csv").string() + " has the header \"" +
                               old_header + "\", but this version of thermodem writes \""));
    CHECK_THAT(r.err, Contains(std::string("(without ") + kColumn + ")") && Contains("another version") &&
                          Contains("nothing was changed") && Contains("the version of thermodem that started it") &&
                          Contains("--force"));
    CHECK_THAT(r.out, !Contains("resumed from"));  // before the run starts
    CHECK(changed_since(before, dir / "a") == std::vector<std::string>{});  // no file written, moved or removed
    CHECK_FALSE(fs::exists(dir / "b"));
  }
  fs::remove_all(dir);
}

TEST_CASE("a sweep fails at once an unfinished run whose outputs another version wrote, and --force runs it "
          "from scratch", "[cli][sweep][resume]") {
  const fs::path dir = scratch_dir("sweep-version");
  write_tiny_study(dir, "vary: {seed: [1, 2]}\n");
  run_ok("sweep sweep.yaml --out out --jobs 1", dir);
  // Run seed=1 killed after its final checkpoint, before its summary, by an older binary.
  const fs::path run = dir / "out" / "runs" / "seed=1";
  fs::remove(run / "sweep_run.json");
  fs::remove(run / "summary.json");
  make_old(run);
  const std::string old_series = slurp(run / "timeseries.csv");
  const std::string log = slurp(run / "run.log");

  const CliResult r = run_cli("sweep sweep.yaml --out out --jobs 1", dir);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);  // a run failed
  CHECK_THAT(r.out, Contains("1 finished before (kept), 0 to run"));  // refused before anything ran
  CHECK_THAT(r.err, Contains("seed=1: exit 2: " + (run / "timeseries.csv").string() + " has the header") &&
                        Contains(std::string("(without ") + kColumn + ")") && Contains("not resumed") &&
                        Contains("--force"));
  CHECK_THAT(r.err, Contains("those that exited 2 fail again until what their message names is fixed"));
  CHECK(slurp(run / "timeseries.csv") == old_series);
  CHECK_FALSE(fs::exists(run / "summary.json"));
  CHECK_THAT(slurp(run / "run.log"), Contains("not resumed"));
  CHECK(slurp(run / "run.log").rfind(log, 0) == 0);  // appended to
  CHECK_THAT(slurp(dir / "out" / "failures.csv"), Contains("seed=1") && Contains("not resumed"));

  run_ok("sweep sweep.yaml --out out --jobs 1 --force", dir);  // from scratch: this version's columns
  CHECK_THAT(slurp(run / "timeseries.csv"), Contains(kColumn));
  CHECK(nlohmann::json::parse(slurp(run / "sweep_run.json"))["resumed"] == false);
  fs::remove_all(dir);
}
