// What a run leaves for its user besides the CSV: timeseries.h5 (the same rows, read back
// with h5py and compared value for value with timeseries.csv) and the ParaView snapshots
// (VTK XML unstructured grids with raw appended data, listed in snapshots.pvd), checked
// against the VTK file format: every array's byte count matches its declared type, size and
// offset, and the broken-bond flags add up to the run's broken bonds.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <map>
#include <regex>

using namespace dem::testing;
using Catch::Contains;
namespace fs = std::filesystem;

namespace {

const char* kCracking = R"(name: outputs
seed: 2
sample:
  build: {elements: 600, box_side_m: 0.86e-3, solid_fraction: 0.55}
  inclusions: {volume_fraction: 0.3, mean_radius_m: 0.17e-3}
materials:
  matrix: {name: glass, E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570, sigma_f_mu_Pa: 2.0e7}
  inclusion: {name: alumina, E_mu_Pa: 2.0e13, R_mu: 0.1, alpha_mu_per_K: 2.0e-6, density_kg_per_m3: 3900, sigma_f_mu_Pa: inf}
integrator: {local_damping: 0.3}
temperature: {initial_K: 393.15}
stages:
  - dilatometry: {delta_T_K: -100, dT_per_iteration_K: 0.1, relax_iterations: 200}
output: {every_iterations: 100, snapshots_every_iterations: 400}
)";

struct DataArray {
  std::string type, name;
  int components = 1;
  std::uint64_t offset = 0;
};

std::size_t type_size(const std::string& t) {
  static const std::map<std::string, std::size_t> sizes{
      {"Float64", 8}, {"Int64", 8}, {"UInt64", 8}, {"Int32", 4}, {"UInt8", 1}};
  return sizes.at(t);
}

std::string attribute(const std::string& tag, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(tag, m, re) ? m[1].str() : std::string();
}

// A .pvd collection's (time value, file) entries, in the order listed.
std::vector<std::pair<double, std::string>> pvd_entries(const fs::path& file) {
  const std::string pvd = slurp(file);
  const std::regex entry("timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"");
  std::vector<std::pair<double, std::string>> listed;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry); it != std::sregex_iterator(); ++it)
    listed.emplace_back(std::stod((*it)[1].str()), (*it)[2].str());
  return listed;
}

}  // namespace

TEST_CASE("a run writes timeseries.h5 equal to its CSV and ParaView snapshots in VTK format", "[cli][outputs]") {
  const fs::path dir = scratch_dir("outputs");
  write_text(dir / "s.yaml", kCracking);
  const CliResult r = run_cli("run s.yaml --out a --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  const std::size_t elements = summary["elements"], bonds = summary["bonds"], broken = summary["broken_bonds"];
  REQUIRE(broken > 0);

  // timeseries.h5 against timeseries.csv, with h5py (the README's reader).
  const std::string py =
      "import csv, h5py, math, sys\n"
      "rows = list(csv.reader(open('a/timeseries.csv')))\n"
      "head = [h.split(' [')[0] for h in rows[0]]\n"
      "units = [h.split(' [')[1].rstrip(']') if ' [' in h else '' for h in rows[0]]\n"
      "g = h5py.File('a/timeseries.h5', 'r')['timeseries']\n"
      "for c, name in enumerate(head):\n"
      "    d = g[name][()]\n"
      "    assert len(d) == len(rows) - 1, (name, len(d))\n"
      "    if name == 'stage':\n"
      "        assert [s.decode() for s in d] == [r[c] for r in rows[1:]], name\n"
      "        continue\n"
      "    assert g[name].attrs['units'].decode() == (units[c] or '1'), (name, g[name].attrs['units'], units[c])\n"
      "    assert 'unit' not in g[name].attrs, name\n"
      "    for k, r in enumerate(rows[1:]):\n"
      "        v = float(r[c]) if r[c] else math.nan\n"
      "        assert (math.isnan(v) and math.isnan(d[k])) or v == d[k], (name, k, v, d[k])\n"
      // The crack surface per volume: 0 while no bond is broken, never falling, at most the summary's.
      "sc, nb = head.index('crack_area_density'), head.index('broken_bonds')\n"
      "assert units[sc] == '1/m', units[sc]\n"
      "S = [float(r[sc]) for r in rows[1:]]\n"
      "assert all(s == 0 for s, r in zip(S, rows[1:]) if int(r[nb]) == 0)\n"
      "assert all(a <= b for a, b in zip(S, S[1:])) and 0 < S[-1] <= float(sys.argv[1])\n"
      "print('h5 ok', len(rows) - 1)\n";
  write_text(dir / "check.py", py);
  REQUIRE(summary["crack_area_density_per_m"].get<double>() > 0);
  const int rc = std::system(("cd '" + dir.string() + "' && /usr/bin/python3 check.py " +
                              nlohmann::json(summary["crack_area_density_per_m"]).dump() + " > py.out 2>&1")
                                 .c_str());
  INFO(slurp(dir / "py.out"));
  CHECK(rc == 0);
  CHECK_THAT(slurp(dir / "py.out"), Contains("h5 ok"));

  // snapshots_by_iteration.pvd lists every snapshot in run order, its iteration as time value;
  // snapshots.pvd lists them by temperature, each time value the snapshot's T_K. Both lie in
  // snapshots/ beside the snapshots they name (the run folder holds no .pvd).
  const auto listed = pvd_entries(dir / "a" / "snapshots" / "snapshots_by_iteration.pvd");
  for (const auto& e : fs::directory_iterator(dir / "a")) CHECK(e.path().extension() != ".pvd");
  REQUIRE(listed.size() >= 3);  // start, every 400 iterations, end
  for (std::size_t k = 1; k < listed.size(); ++k) CHECK(listed[k].first > listed[k - 1].first);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "a" / "snapshots")) files += e.path().extension() == ".vtu";
  CHECK(files == listed.size());
  for (const auto& [iteration, file] : listed)
    CHECK(file == "snapshot_" + std::string(12 - std::to_string(static_cast<std::uint64_t>(iteration)).size(), '0') +
                      std::to_string(static_cast<std::uint64_t>(iteration)) + ".vtu");
  const auto by_T = pvd_entries(dir / "a" / "snapshots" / "snapshots.pvd");
  REQUIRE(by_T.size() == listed.size());  // this cooling's snapshots are at distinct temperatures
  for (std::size_t k = 1; k < by_T.size(); ++k) CHECK(by_T[k].first > by_T[k - 1].first);
  CHECK(by_T.front().first == Approx(293.15).margin(1e-9));  // the final state, listed at its temperature
  CHECK(by_T.front().second == listed.back().second);
  CHECK(by_T.back().first == Approx(393.15).margin(1e-9));   // the start

  const std::string vtu = slurp(dir / "a" / "snapshots" / listed.back().second);
  REQUIRE_THAT(vtu.substr(0, 200), Contains("type=\"UnstructuredGrid\"") && Contains("header_type=\"UInt64\""));
  const std::size_t marker = vtu.find("<AppendedData encoding=\"raw\">");
  REQUIRE(marker != std::string::npos);
  const std::size_t base = vtu.find('_', marker) + 1;
  CHECK(vtu.find("NumberOfPoints=\"" + std::to_string(elements) + "\"") != std::string::npos);
  CHECK(vtu.find("NumberOfCells=\"" + std::to_string(bonds) + "\"") != std::string::npos);
  std::map<std::string, DataArray> arrays;
  const std::regex tag("<DataArray [^>]*/>");
  const std::string xml = vtu.substr(0, marker);
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string t = it->str();
    DataArray a{attribute(t, "type"), attribute(t, "Name"), 1, std::stoull(attribute(t, "offset"))};
    if (!attribute(t, "NumberOfComponents").empty()) a.components = std::stoi(attribute(t, "NumberOfComponents"));
    arrays[a.name] = a;
  }
  const std::map<std::string, std::size_t> tuples{
      {"position_m", elements},  {"radius", elements},       {"phase", elements},   {"displacement_m", elements},
      {"velocity_m_per_s", elements}, {"broken_bonds", elements}, {"broken", bonds}, {"type", bonds},
      {"axial_force_N", bonds}, {"break_T_K", bonds},        {"break_iteration", bonds},
      {"connectivity", 2 * bonds}, {"offsets", bonds},        {"types", bonds},      {"time_s", 1},
      {"T_K", 1},               {"iteration", 1},           {"broken_bonds_total", 1}};
  for (const auto& [name, n] : tuples) {
    INFO(name);
    REQUIRE(arrays.count(name) == 1);
    const DataArray& a = arrays[name];
    std::uint64_t bytes = 0;
    REQUIRE(base + a.offset + 8 <= vtu.size());
    std::memcpy(&bytes, vtu.data() + base + a.offset, 8);
    CHECK(bytes == n * a.components * type_size(a.type));
  }
  // The cracks: the bond flags add up to the run's broken bonds; the final temperature.
  std::uint64_t n_broken = 0;
  const char* flags = vtu.data() + base + arrays["broken"].offset + 8;
  for (std::size_t k = 0; k < bonds; ++k) n_broken += static_cast<std::uint8_t>(flags[k]);
  CHECK(n_broken == broken);
  double T = 0;
  std::memcpy(&T, vtu.data() + base + arrays["T_K"].offset + 8, 8);
  CHECK(T == Approx(293.15).margin(1e-9));
}

TEST_CASE("a bad snapshots_every_iterations names the key", "[cli][outputs]") {
  const fs::path dir = scratch_dir("outputs-bad");
  std::string text = kCracking;
  text.replace(text.find("snapshots_every_iterations: 400"), 31, "snapshots_every_iterations: -4");
  write_text(dir / "s.yaml", text);
  const CliResult r = run_cli("run s.yaml --out a", dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("s.yaml") && Contains("snapshots_every_iterations"));
}

TEST_CASE("a thermal cycle's snapshots by temperature leg, and thermodem export writes a checkpoint as the run's snapshot",
          "[cli][outputs]") {
  const fs::path dir = scratch_dir("export");
  std::string text = kCracking;
  text.replace(text.find("  - dilatometry:"), std::string::npos,
               "  - schedule: {points: [[0, 393.15], [300, 333.15], [600, 393.15]], master_step_s: 100,\n"
               "               max_dT_per_iteration_K: 0.1}\n"
               "output: {every_iterations: 100, snapshots_every_iterations: 150}\n");
  write_text(dir / "s.yaml", text);
  const CliResult r = run_cli("run s.yaml --out a --threads 1", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  REQUIRE(summary["broken_bonds"].get<std::size_t>() > 0);
  // Down, then up: two legs by temperature, each in increasing T; snapshots.pvd is the last.
  const fs::path pvd = dir / "a" / "snapshots";
  const auto down = pvd_entries(pvd / "snapshots_leg1.pvd"), up = pvd_entries(pvd / "snapshots_leg2.pvd");
  CHECK_FALSE(fs::exists(pvd / "snapshots_leg3.pvd"));
  CHECK(slurp(pvd / "snapshots.pvd") == slurp(pvd / "snapshots_leg2.pvd"));
  REQUIRE(down.size() >= 3);
  REQUIRE(up.size() >= 3);
  CHECK(down.back().first == Approx(393.15).margin(1e-9));  // the start
  CHECK(up.back().first == Approx(393.15).margin(1e-9));    // the end
  CHECK(down.front().second == up.front().second);           // the turning point is in both
  CHECK(down.back().second < up.back().second);              // file names carry the iteration
  CHECK(pvd_entries(pvd / "snapshots_by_iteration.pvd").size() == down.size() + up.size() - 1);
  // final.h5 is the end of the schedule stage, the run's last snapshot: the same bytes.
  const CliResult e = run_cli("export a/checkpoints/final.h5 --out e/final.vtu", dir);
  INFO(e.out << e.err);
  REQUIRE(e.exit_code == 0);
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%012llu.vtu", summary["iterations"].get<unsigned long long>());
  REQUIRE(fs::exists(dir / "a" / "snapshots" / name));
  CHECK(slurp(dir / "e" / "final.vtu") == slurp(dir / "a" / "snapshots" / name));
  // A run folder: its newest complete checkpoint.
  REQUIRE(run_cli("export a --out e/dir.vtu", dir).exit_code == 0);
  CHECK(slurp(dir / "e" / "dir.vtu") == slurp(dir / "e" / "final.vtu"));

  const CliResult txt = run_cli("export a/checkpoints/final.h5 --out e/final.txt", dir);
  CHECK(txt.exit_code == 2);
  CHECK_THAT(txt.err, Contains("--out must name a .vtu file"));
  const CliResult missing = run_cli("export nothing.h5 --out e/n.vtu", dir);
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("nothing.h5"));
  CHECK_FALSE(fs::exists(dir / "e" / "n.vtu"));
}

TEST_CASE("the bundled default writes a few ParaView snapshots into snapshots/, and snapshots_every_iterations=0 none",
          "[cli][outputs]") {
  const fs::path dir = scratch_dir("outputs-default");
  // The default at 200 elements in its element size, ramped at 1 K per iteration: the same stages.
  const std::string small = " --threads 1 --quiet --set sample.build.elements=200 --set sample.build.box_side_m=5.972e-4"
                            " --set sample.inclusions.mean_radius_m=150e-6"
                            " --set stages[0].dilatometry.dT_per_iteration_K=1.0";
  const CliResult r = run_cli("run --out a" + small, dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "a" / "summary.json"));
  // At each stage start, every 4,000 iterations, at the end: 2 stages, 1 + the iterations / 4,000.
  const auto listed = pvd_entries(dir / "a" / "snapshots" / "snapshots_by_iteration.pvd");
  CHECK(listed.size() >= 3);
  CHECK(listed.size() <= 3 + summary["iterations"].get<std::size_t>() / 4000);
  CHECK(listed.back().first == summary["iterations"].get<double>());
  CHECK(fs::exists(dir / "a" / "snapshots" / "snapshots.pvd"));
  CHECK_FALSE(fs::exists(dir / "a" / "snapshots.pvd"));
  const CliResult off = run_cli("run --out b --set output.snapshots_every_iterations=0" + small, dir);
  INFO(off.err);
  REQUIRE(off.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "b" / "snapshots"));
}
