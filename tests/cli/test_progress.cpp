// The progress of `thermodem run` off a terminal (stderr to a file, as in a batch log): plain
// lines every --progress-every seconds with the stage, its fraction done, the time left and the
// broken bonds; --quiet: nothing on stderr; a negative --progress-every: exit 2.
#include "support/cli.hpp"

#include <catch2/catch.hpp>

#include <regex>
#include <sstream>

using namespace dem::testing;
using Catch::Contains;

namespace {

// A relaxation and a dilatometry on 300 elements, long enough (a few thousand iterations, about
// a second) for several lines of each at --progress-every 0.02.
const char* kScenario = R"(name: progress
sample:
  build: {elements: 300, box_side_m: 6.0e-4, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 5.2e12, R_mu: 0.1, alpha_mu_per_K: 11.6e-6, density_kg_per_m3: 2570}
stages:
  - relax: {iterations: 3000}
  - dilatometry: {delta_T_K: 150, dT_per_iteration_K: 0.1, relax_iterations: 300}
)";

struct Line {
  std::size_t stage = 0, stages = 0;
  std::string kind;
  double percent = 0;
  unsigned long long broken = 0;
  bool stage_left = false, run_left = false;
};

std::vector<Line> progress_lines(const std::string& err) {
  static const std::regex head(R"(^\[stage (\d+)/(\d+) (\w+)\] +([0-9.]+)% .* broken (\d+))");
  std::vector<Line> lines;
  std::istringstream in(err);
  std::string s;
  std::smatch m;
  while (std::getline(in, s)) {
    if (!std::regex_search(s, m, head)) continue;
    Line l;
    l.stage = std::stoul(m[1]);
    l.stages = std::stoul(m[2]);
    l.kind = m[3];
    l.percent = std::stod(m[4]);
    l.broken = std::stoull(m[5]);
    l.stage_left = std::regex_search(s, std::regex(R"(stage left [0-9.]+ (s|min|h))"));
    l.run_left = std::regex_search(s, std::regex(R"(run left [0-9.]+ (s|min|h))"));
    lines.push_back(l);
  }
  return lines;
}

}  // namespace

TEST_CASE("off a terminal, run prints a progress line every --progress-every seconds", "[cli][progress][slow]") {
  const auto dir = scratch_dir("progress");
  write_text(dir / "p.yaml", kScenario);
  const CliResult r = run_cli("run p.yaml --out res --progress-every 0.02", dir);
  REQUIRE(r.exit_code == 0);
  const std::vector<Line> lines = progress_lines(r.err);
  INFO(r.err);
  REQUIRE(lines.size() >= 3);
  double last_percent = -1;
  std::size_t last_stage = 0;
  unsigned long long last_broken = 0;
  bool relax_seen = false, dilatometry_seen = false;
  for (const Line& l : lines) {
    CHECK(l.stages == 2);
    CHECK(l.stage >= 1);
    CHECK(l.stage <= 2);
    CHECK(l.kind == (l.stage == 1 ? "relax" : "dilatometry"));
    relax_seen |= l.stage == 1;
    dilatometry_seen |= l.stage == 2;
    // A fraction in [0, 100] %, never decreasing within a stage; the broken bonds never decrease.
    CHECK(l.percent >= 0);
    CHECK(l.percent <= 100);
    if (l.stage == last_stage) CHECK(l.percent >= last_percent);
    CHECK(l.broken >= last_broken);
    // Both stages' iteration counts are known: the stage's time left and the run's.
    CHECK(l.stage_left);
    CHECK(l.run_left);
    last_percent = l.percent;
    last_stage = l.stage;
    last_broken = l.broken;
  }
  CHECK(relax_seen);
  CHECK(dilatometry_seen);
  // No terminal control codes in a log.
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK(r.err.find('\033') == std::string::npos);

  SECTION("--progress-every 0: no progress lines") {
    const CliResult q = run_cli("run p.yaml --out res0 --progress-every 0", dir);
    REQUIRE(q.exit_code == 0);
    CHECK(progress_lines(q.err).empty());
    CHECK_THAT(q.out, Contains("relax"));
  }
  SECTION("--quiet: nothing on stderr nor stdout for a good run") {
    const CliResult q = run_cli("run p.yaml --out resq --quiet --progress-every 0.02", dir);
    REQUIRE(q.exit_code == 0);
    CHECK(q.err.empty());
    CHECK(q.out.empty());
    CHECK(std::filesystem::exists(dir / "resq" / "summary.json"));
  }
}

TEST_CASE("the run's time left is not told from a pace that is not the later stages'", "[cli][progress][slow]") {
  // A relaxation then a static dilatometry: the relaxation's iterations per second say nothing
  // of a static solve's time, so the relaxation's lines give the stage's time left only.
  const auto dir = scratch_dir("progress-static");
  std::string scenario = kScenario;
  const std::string ramp = "dT_per_iteration_K: 0.1, relax_iterations: 300}";
  scenario.replace(scenario.find(ramp), ramp.size(), "dT_per_iteration_K: 0.1, relax_iterations: 300, solver: static}");
  write_text(dir / "p.yaml", scenario);
  const CliResult r = run_cli("run p.yaml --out res --progress-every 0.02", dir);
  REQUIRE(r.exit_code == 0);
  INFO(r.err);
  std::size_t relax_lines = 0;
  for (const Line& l : progress_lines(r.err)) {
    if (l.stage != 1) continue;
    ++relax_lines;
    CHECK(l.stage_left);
    CHECK_FALSE(l.run_left);
  }
  CHECK(relax_lines >= 2);
}

TEST_CASE("a negative --progress-every is exit 2 naming the option", "[cli][progress]") {
  const auto dir = scratch_dir("progress-bad");
  write_text(dir / "p.yaml", kScenario);
  for (const char* cmd : {"run p.yaml --out res --progress-every -1", "resume res --out res2 --progress-every -1",
                          "branch res --out res3 --progress-every -1 s.csv"}) {
    INFO(cmd);
    const CliResult r = run_cli(cmd, dir);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("--progress-every"));
    CHECK_FALSE(std::filesystem::exists(dir / "res" / "summary.json"));
  }
}
