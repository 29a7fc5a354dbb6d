// The one atomic write (checkpoints/atomic_write.hpp): the target is the whole new file or the
// old one, never a part, and no temporary file is left behind, whatever fails.
#include "support/cli.hpp"
#include "support/lattice.hpp"
#include "thermodem/checkpoints/atomic_write.hpp"
#include "thermodem/checkpoints/sample_file.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

}  // namespace

TEST_CASE("atomic write: the whole file or the old one, and no temporary left, whatever fails", "[checkpoint]") {
  const fs::path dir = scratch_dir("atomic-write");
  const fs::path target = dir / "out.json";
  dem::write_atomically(target, std::string("{\"a\": 1}\n"));
  CHECK(slurp(target) == "{\"a\": 1}\n");
  CHECK(files_in(dir) == 1);
  CHECK(dem::temporary_path(target).filename().string().rfind("out.json.tmp-", 0) == 0);

  SECTION("a failing writer: the exception goes through, the old file stays") {
    CHECK_THROWS_WITH(dem::write_atomically(target, [](const fs::path& tmp) {
                        write_text(tmp, "half");
                        throw std::runtime_error("disk on fire");
                      }),
                      "disk on fire");
    CHECK(slurp(target) == "{\"a\": 1}\n");
    CHECK(files_in(dir) == 1);
  }
  SECTION("a folder that does not exist: the error names the target and the step") {
    CHECK_THROWS_WITH(dem::write_atomically(dir / "none" / "x.json", std::string("x")),
                      Contains((dir / "none" / "x.json").string() + ": cannot write: creating") &&
                          Contains("No such file or directory"));
  }
  SECTION("a target the rename cannot replace (a folder holding a file): refused, the temporary removed") {
    fs::create_directories(dir / "busy");
    write_text(dir / "busy" / "inside", "keep");
    CHECK_THROWS_AS(dem::write_atomically(dir / "busy", std::string("x")), dem::AtomicWriteError);
    CHECK_THROWS_WITH(dem::write_atomically(dir / "busy", std::string("x")), Contains("renaming"));
    CHECK(slurp(dir / "busy" / "inside") == "keep");
    CHECK(files_in(dir) == 1);
  }
  SECTION("the writers of sample files and checkpoints go through it: their errors name the file") {
    // A file that cannot be written fails the run (AtomicWriteError, exit 1), not bad input.
    const fs::path sample = dir / "none" / "s.h5";
    CHECK_THROWS_AS(dem::write_sample(cubic_lattice(3, 1e-4), sample), dem::AtomicWriteError);
    CHECK_THROWS_WITH(dem::write_sample(cubic_lattice(3, 1e-4), sample), Contains(sample.string()));
    dem::write_sample(cubic_lattice(3, 1e-4), dir / "s.h5");
    CHECK(dem::read_sample(dir / "s.h5").radius.size() == 27);
    CHECK(files_in(dir) == 2);
  }
}
