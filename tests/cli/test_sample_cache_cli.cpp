// `thermodem run --sample-cache DIR` and a sweep's DIR/samples/: a run whose sample was read from
// the cache gives the same bytes as one that built it, a damaged cache file is built again with a
// warning, and a sweep builds each distinct sample once.
#include "support/sweep.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

// The physics of a checkpoint as bytes (/meta and the thread count are not physics).
std::vector<std::byte> physics(const fs::path& file) {
  dem::Checkpoint c = dem::read_checkpoint(file);
  c.meta = {};
  c.engine.settings.threads = 0;
  return dem::serialize_checkpoint(c);
}

// The sample record of a run's timings.json.
nlohmann::json sample_timing(const fs::path& run) {
  return nlohmann::json::parse(slurp(run / "timings.json")).at("sample");
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(e.path());
  return out;
}

}  // namespace

TEST_CASE("run --sample-cache: a cold and a warm cache give the uncached run's bytes", "[cli][sample_cache]") {
  const fs::path dir = scratch_dir("sample-cache-run");
  write_tiny_study(dir, "vary: {seed: [1]}\n");
  const std::string run = "run scen/base.yaml --threads 1 --progress-every 0 --out ";
  run_ok(run + "u", dir);
  const CliResult cold = run_ok(run + "a --sample-cache c", dir);
  const CliResult warm = run_ok(run + "b --sample-cache c", dir);

  const std::vector<fs::path> cached = files_in(dir / "c");
  REQUIRE(cached.size() == 1);
  CHECK_THAT(cold.out, Contains("written to the cache " + (fs::path("c") / cached[0].filename()).string()));
  CHECK_THAT(warm.out, Contains("sample: from the cache"));
  CHECK(sample_timing(dir / "u")["source"] == "built");
  CHECK(sample_timing(dir / "a")["source"] == "built");
  CHECK(sample_timing(dir / "b")["source"] == "cache");
  CHECK(sample_timing(dir / "b")["cache_file"] == fs::absolute(cached[0]).string());
  for (const char* out : {"a", "b"}) {
    INFO("run " << out << " against the uncached run");
    CHECK(slurp(dir / out / "summary.json") == slurp(dir / "u" / "summary.json"));
    CHECK(slurp(dir / out / "timeseries.csv") == slurp(dir / "u" / "timeseries.csv"));
    CHECK(physics(dir / out / "checkpoints" / "final.h5") == physics(dir / "u" / "checkpoints" / "final.h5"));
  }

  // A truncated cache file: built again, overwritten, one warning naming it; the same results.
  fs::resize_file(cached[0], fs::file_size(cached[0]) / 3);
  const CliResult damaged = run_ok(run + "d --sample-cache c", dir);
  CHECK_THAT(damaged.err, Contains("warning: sample cache:") && Contains(cached[0].filename().string()) &&
                              Contains("built again and overwritten"));
  CHECK(slurp(dir / "d" / "summary.json") == slurp(dir / "u" / "summary.json"));
  const CliResult healed = run_ok(run + "e --sample-cache c", dir);
  CHECK_THAT(healed.out, Contains("sample: from the cache"));
  CHECK(healed.err.find("warning") == std::string::npos);
}

TEST_CASE("two runs that miss the same key at once both build it, and the cache holds one whole file",
          "[cli][sample_cache]") {
  const fs::path dir = scratch_dir("sample-cache-race");
  write_tiny_study(dir, "vary: {seed: [1]}\n");
  run_ok("run scen/base.yaml --threads 1 --progress-every 0 --out u", dir);
  std::vector<pid_t> pids;
  for (const char* out : {"a", "b"})
    pids.push_back(spawn_cli({"run", "scen/base.yaml", "--threads", "1", "--progress-every", "0", "--out", out,
                              "--sample-cache", "c"},
                             dir, out));
  for (const pid_t pid : pids) {
    REQUIRE(pid > 0);
    int status = 0;
    REQUIRE(::waitpid(pid, &status, 0) == pid);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }
  const std::vector<fs::path> cached = files_in(dir / "c");  // no temporary left beside it
  REQUIRE(cached.size() == 1);
  CHECK(cached[0].extension() == ".h5");
  for (const char* out : {"a", "b"}) {
    INFO("run " << out << ": " << slurp(dir / (std::string(out) + ".stderr")));
    CHECK(slurp(dir / (std::string(out) + ".stderr")).find("warning") == std::string::npos);
    CHECK(slurp(dir / out / "summary.json") == slurp(dir / "u" / "summary.json"));
  }
  const CliResult later = run_ok("run scen/base.yaml --threads 1 --progress-every 0 --out d --sample-cache c", dir);
  CHECK_THAT(later.out, Contains("sample: from the cache"));
}

TEST_CASE("a sweep writes one sample per distinct build into DIR/samples/, with the tables of a sweep without",
          "[cli][sweep][sample_cache]") {
  const fs::path dir = scratch_dir("sample-cache-sweep");
  write_tiny_study(dir, kTinyVary);  // 2 inclusion fractions x 2 seeds: 2 distinct samples
  run_ok("sweep sweep.yaml --out s --jobs 2", dir);
  run_ok("sweep sweep.yaml --out n --jobs 2 --no-sample-cache", dir);
  const std::vector<fs::path> samples = files_in(dir / "s" / "samples");
  CHECK(samples.size() == 2);
  CHECK_FALSE(fs::exists(dir / "n" / "samples"));
  check_same_tables(dir / "s", dir / "n");
  std::size_t hits = 0;
  for (const auto& e : fs::directory_iterator(dir / "s" / "runs")) {
    const std::string log = slurp(e.path() / "run.log");
    CHECK_THAT(log, Contains("--sample-cache"));
    hits += log.find("sample: from the cache") != std::string::npos;
    CHECK(slurp(e.path() / "summary.json") == slurp(dir / "n" / "runs" / e.path().filename() / "summary.json"));
  }
  // Two runs at a time over the seeds 1, 2, 1, 2: the first two build, the others (started when
  // one of them ended) read.
  CHECK(hits == 2);
}
