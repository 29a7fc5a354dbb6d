// Files written by an earlier build still read: a sample file, a checkpoint and a table file
// (with the old `unit` attribute), kept in tests/checkpoint/data/ as that build wrote them:
//   sample_v1.h5                thermodem pack --elements 24 --side 3e-4 --seed 3 --boundary walls
//   checkpoint_v3.h5            thermodem run checkpoint_v3.yaml --threads 1 (its checkpoints/final.h5)
//   history_unit_attribute.h5   the same run's history.h5, units in `unit` attributes
// Each is read, written again by this build and read back to the same values; the sample and
// the checkpoint also with their `units` attributes renamed to the old `unit`.
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/file_kind.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/checkpoints/table_file.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace dem;
using Catch::Matchers::Contains;

namespace {

const fs::path kData = fs::path(THERMODEM_SOURCE_DIR) / "tests" / "checkpoint" / "data";

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("thermodem-test-old-files-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

bool same_sample(const SampleGeometry& a, const SampleGeometry& b) {
  const auto same_pair = [](const BondPair& x, const BondPair& y) { return x.i == y.i && x.j == y.j; };
  return a.position == b.position && a.radius == b.radius && a.phase == b.phase &&
         std::equal(a.bonds.begin(), a.bonds.end(), b.bonds.begin(), b.bonds.end(), same_pair) &&
         a.faces == b.faces && a.box_min == b.box_min && a.box_max == b.box_max && a.seed == b.seed &&
         a.provenance == b.provenance;
}

// Copies `from` to `to` with every `units` attribute renamed `unit` (h5py, Debian's python3-h5py).
void rename_units(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  const fs::path script = to.parent_path() / "rename_units.py";
  std::ofstream(script) << "import h5py, sys\n"
                           "def rename(name, obj):\n"
                           "    if 'units' in obj.attrs:\n"
                           "        obj.attrs['unit'] = obj.attrs['units']\n"
                           "        del obj.attrs['units']\n"
                           "with h5py.File(sys.argv[1], 'r+') as f:\n"
                           "    f.visititems(rename)\n";
  const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + to.string() + "'";
  REQUIRE(std::system(command.c_str()) == 0);
}

}  // namespace

TEST_CASE("a sample file and a checkpoint whose units are in `unit` attributes read as with `units`",
          "[checkpoint][old_files]") {
  TempDir dir;
  rename_units(kData / "sample_v1.h5", dir.path / "sample_unit.h5");
  CHECK(same_sample(read_sample(dir.path / "sample_unit.h5"), read_sample(kData / "sample_v1.h5")));
  rename_units(kData / "checkpoint_v3.h5", dir.path / "checkpoint_unit.h5");
  CHECK(serialize_checkpoint(read_checkpoint(dir.path / "checkpoint_unit.h5")) ==
        serialize_checkpoint(read_checkpoint(kData / "checkpoint_v3.h5")));
}

TEST_CASE("a sample file written by an earlier build reads, and writes back the same sample",
          "[checkpoint][old_files]") {
  const SampleGeometry s = read_sample(kData / "sample_v1.h5");
  // What `pack` was asked for: 24 elements, seed 3, a cube of side 0.3 mm (the box is that
  // cube; 1e-15 m is round-off on 3e-4 m).
  CHECK(s.size() == 24);
  CHECK(s.seed == 3);
  CHECK_THAT(s.provenance, Contains("elements=24"));
  for (int k = 0; k < 3; ++k) CHECK(s.box_max[k] - s.box_min[k] == Approx(3e-4).margin(1e-15));
  CHECK(!s.bonds.empty());
  for (int f = 0; f < kFaceCount; ++f) CHECK(!s.faces[static_cast<std::size_t>(f)].empty());

  TempDir dir;
  write_sample(s, dir.path / "again.h5");
  CHECK(same_sample(read_sample(dir.path / "again.h5"), s));
}

TEST_CASE("a checkpoint written by an earlier build reads, and writes back the same checkpoint",
          "[checkpoint][old_files]") {
  const Checkpoint c = read_checkpoint(kData / "checkpoint_v3.h5");
  // What checkpoint_v3.yaml asked for: 40 elements, one schedule stage from 723.15 K to
  // 643.15 K over 86 s in master steps of 43 s (2 advances), the run over (stage index 1).
  CHECK(c.format_version == 3);
  CHECK(c.scenario_name == "fixture_tiny");
  CHECK(c.engine.elements.size() == 40);
  CHECK(c.engine.temperature_K == Approx(643.15).margin(1e-9));
  CHECK(c.engine.temperature_field_K.empty());  // before format 6: the uniform temperature
  CHECK(c.stepper.history.records == 2);
  CHECK(c.run.stage_index == 1);
  // Every broken bond is in the break log once.
  const auto broken = std::count(c.engine.bonds.broken.begin(), c.engine.bonds.broken.end(), std::uint8_t{1});
  CHECK(broken > 0);
  CHECK(c.engine.break_log.size() == static_cast<std::size_t>(broken));

  TempDir dir;
  write_checkpoint(c, dir.path / "again.h5");
  CHECK(serialize_checkpoint(read_checkpoint(dir.path / "again.h5")) == serialize_checkpoint(c));
}

TEST_CASE("a table file whose units are in the old `unit` attribute shows them, as a new one does",
          "[checkpoint][old_files]") {
  const FileIdentity old = identify_file(kData / "history_unit_attribute.h5");
  REQUIRE(old.kind == FileKind::table);
  CHECK(old.group == "history");
  CHECK(old.rows == 2);  // the run's 2 advances
  CHECK(std::find(old.columns.begin(), old.columns.end(), "T_K [K]") != old.columns.end());

  TempDir dir;
  write_table_hdf5(dir.path / "new.h5", "a table", {{"T_K", "K", {723.15, 643.15}}}, {}, "history");
  const FileIdentity now = identify_file(dir.path / "new.h5");
  REQUIRE(now.kind == FileKind::table);
  CHECK(now.columns == std::vector<std::string>{"T_K [K]"});
  CHECK(now.rows == 2);
}
