// tools/study_record.sh: a sweep folder's record, small enough for version control and free of
// this machine's paths, which another machine continues with the same sweep command.
#include "support/sweep.hpp"

#include <catch2/catch.hpp>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

// The .origin files in `dir` (the sweep's notes of where each input was copied from).
std::size_t origin_files(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.path().extension() == ".origin";
  return n;
}

}  // namespace

TEST_CASE("a study record (tools/study_record.sh) is a sweep folder another machine continues: "
          "its runs kept, the others run, the same tables",
          "[cli][sweep]") {
  const std::string vary = "vary: {seed: [1, 2]}\n";
  const fs::path dir = scratch_dir("sweep-record");
  write_tiny_study(dir, vary);
  run_ok("sweep sweep.yaml --out whole --jobs 2", dir);
  // A sweep that stopped after its first run: the second run's folder holds no finished record.
  fs::copy(dir / "whole", dir / "part", fs::copy_options::recursive);
  fs::remove(dir / "part" / "runs" / "seed=2" / "sweep_run.json");
  const std::string record = std::string(THERMODEM_SOURCE_DIR) + "/tools/study_record.sh";
  const CliResult made = run_command(record + " part record", dir, "record");
  INFO(made.out << made.err);
  REQUIRE(made.exit_code == 0);
  CHECK_THAT(made.out, Contains("1 of 2 runs finished and kept"));
  CHECK_FALSE(fs::exists(dir / "record" / "runs" / "seed=1" / "checkpoints"));
  CHECK_FALSE(fs::exists(dir / "record" / "runs" / "seed=2"));
  // The material inputs are kept; the .origin files beside them (this machine's paths) are not.
  CHECK(origin_files(dir / "part" / "inputs") > 0);
  CHECK(fs::exists(dir / "record" / "inputs"));
  CHECK(origin_files(dir / "record" / "inputs") == 0);
  CHECK(fs::directory_iterator(dir / "record" / "inputs") != fs::directory_iterator());
  // "Another machine": the record copied to a fresh folder, given to the same command.
  fs::copy(dir / "record", dir / "elsewhere", fs::copy_options::recursive);
  const CliResult again = run_ok("sweep sweep.yaml --out elsewhere --jobs 2", dir);
  CHECK_THAT(again.out, Contains("1 finished before (kept), 1 to run"));
  check_same_tables(dir / "whole", dir / "elsewhere");
  // Bad usage: exit 2 naming what is wrong.
  const CliResult bad = run_command(record + " sweep.yaml record2", dir, "bad");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("not the --out folder of a thermodem sweep"));
}
