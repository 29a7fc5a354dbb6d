// `thermodem pack`: a sample file and its statistics for both packing boundaries, and a bad
// --boundary refused with the choices named.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace dem::testing;
namespace fs = std::filesystem;

TEST_CASE("pack --json writes the sample and its statistics, periodic by default or against walls",
          "[cli][pack]") {
  const fs::path dir = scratch_dir("pack");
  const CliResult periodic = run_cli("pack --elements 600 --side 0.9e-3 --seed 4 --json --out p.h5", dir);
  INFO(periodic.err);
  REQUIRE(periodic.exit_code == 0);
  const CliResult walls =
      run_cli("pack --elements 600 --side 0.9e-3 --seed 4 --boundary walls --json --out w.h5", dir);
  INFO(walls.err);
  REQUIRE(walls.exit_code == 0);
  CHECK(fs::file_size(dir / "p.h5") > 0);
  CHECK(fs::file_size(dir / "w.h5") > 0);
  const nlohmann::json p = nlohmann::json::parse(periodic.out), w = nlohmann::json::parse(walls.out);
  CHECK(p["boundary"] == "periodic");
  CHECK(w["boundary"] == "walls");
  for (const nlohmann::json* j : {&p, &w}) {
    CHECK((*j)["elements"].get<int>() == 600);
    CHECK((*j)["solid_fraction"].get<double>() == Approx(0.60).margin(0.015));
    CHECK((*j)["coordination"].get<double>() > 11.0);
    CHECK((*j)["interior_elements"].get<int>() > 0);
  }
  // The periodic relaxation reaches its overlap tolerance (0.01 r_mean); against walls a box of
  // 600 elements jams at 0.60 (max overlap 0.079 with this seed), hence the lower fraction of
  // the small wall-packed samples of the builder tests.
  CHECK(p["max_overlap_ratio"].get<double>() < 0.011);
  CHECK(w["max_overlap_ratio"].get<double>() > p["max_overlap_ratio"].get<double>());
  // 600 elements leave a bulk of a few hundred: the periodic one holds the target within the
  // sampling noise, the walls' one is denser (the wall layers pack looser, BENCHMARKS.md).
  INFO("interior solid fraction: periodic " << p["interior_solid_fraction"] << ", walls "
                                            << w["interior_solid_fraction"]);
  CHECK(p["interior_solid_fraction"].get<double>() == Approx(0.60).margin(0.025));
  CHECK(w["interior_solid_fraction"].get<double>() > p["interior_solid_fraction"].get<double>() + 0.02);
}

TEST_CASE("pack --out makes the folders it names, or refuses a folder it cannot make before packing",
          "[cli][pack]") {
  // `thermodem pack ... --out samples/s10k.h5` from a folder without samples/: the folders are
  // made before the packing runs, and one that cannot be made is bad input (exit 2).
  const fs::path dir = scratch_dir("pack_folders");
  const CliResult made = run_cli("pack --elements 60 --side 0.4e-3 --seed 1 --out samples/new/s.h5", dir);
  INFO(made.err);
  CHECK(made.exit_code == 0);
  CHECK(fs::file_size(dir / "samples" / "new" / "s.h5") > 0);
  { std::ofstream(dir / "a_file") << "x"; }
  const CliResult refused = run_cli("pack --elements 60 --side 0.4e-3 --seed 1 --out a_file/s.h5", dir);
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Catch::Matchers::Contains("--out a_file/s.h5: cannot create its folder a_file"));
}

TEST_CASE("pack refuses an unknown --boundary and names the choices", "[cli][pack]") {
  const fs::path dir = scratch_dir("pack-bad");
  const CliResult r = run_cli("pack --elements 600 --side 0.9e-3 --boundary open --out x.h5", dir);
  CHECK(r.exit_code != 0);
  CHECK(r.err.find("--boundary") != std::string::npos);
  CHECK(r.err.find("walls") != std::string::npos);
  CHECK(r.err.find("periodic") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x.h5"));
}

// The FMU's build packs its sample without the driver (fmi_wrapper/generator/pack_sample.cpp):
// the file must be the one `thermodem pack` writes with the options fmi_wrapper/CMakeLists.txt
// names, byte for byte.
TEST_CASE("the FMU's bundled sample is the file thermodem pack writes with the same options", "[cli][pack][fmi]") {
  const fs::path dir = scratch_dir("pack_fmu");
  const CliResult r = run_cli("pack --elements 2000 --side 1.2866e-3 --seed 1 --out s.h5", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const fs::path bundled = fs::path(THERMODEM_BUILD_DIR) / "fmu" / "resources" / "sample.h5";
  REQUIRE(fs::is_regular_file(bundled));
  CHECK(slurp(dir / "s.h5") == slurp(bundled));
}
