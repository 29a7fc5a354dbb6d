// `thermodem bench-threads`: every cell of the table ends in the same state, and the busy
// processes it starts are gone when it returns. (No timings are checked.)
#include "support/cli.hpp"

#include <catch2/catch.hpp>

#include <regex>
#include <sstream>

using namespace dem::testing;
namespace fs = std::filesystem;

TEST_CASE("bench-threads prints each thread count quiet and busy, the same state in all, and stops its busy process",
          "[cli][bench][threads]") {
  const fs::path dir = scratch_dir("bench_threads");
  const CliResult r = run_cli("bench-threads --elements 1100 --threads 0 1 2 --seconds 0.02 --rounds 2", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* line : {"  quiet (load average", "  busy (load average", "    threads 0: ", "    threads 1: ",
                           "    threads 2: ", "    exactly 2: ", "    threads 2 against 1 with a core busy: ",
                           "    exactly 2 against 1 with a core busy: ",
                           "final states bit-identical across thread counts and loads: yes"})
    CHECK(r.out.find(line) != std::string::npos);
  const std::regex stopped("busy process\\(es\\) ([0-9]+) stopped and reaped");
  std::smatch m;
  REQUIRE(std::regex_search(r.out, m, stopped));
  CHECK_FALSE(fs::exists("/proc/" + m[1].str()));  // killed and reaped, not left spinning
  CHECK(run_cli("bench-threads --seconds 0", dir).exit_code == 2);
  CHECK(run_cli("bench-threads --busy 0", dir).exit_code == 2);
  CHECK(run_cli("bench-threads --exact 0", dir).exit_code == 2);
}
