// The scenario reader: a full scenario, defaults, and one case per class of error.
#include "thermodem/scenario/overrides.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using dem::parse_scenario;
using dem::ScenarioError;

namespace {

const char* const kOrigin = "scenarios/x.yaml";

const std::string kFull = R"(name: free_expansion
seed: 7
threads: 2
sample:
  build:
    elements: 10000
    box_side_m: 2.2e-3
    radius_range: 0.25
    solid_fraction: 0.60
    seed: 3
    face_tolerance: 0.3
    boundary: walls
materials:
  matrix:
    name: glass
    E_mu_Pa: 5.2e12
    R_mu: 0.1
    nu_mu: 0.25
    alpha_mu_per_K: 11.6e-6
    density_kg_per_m3: 2570
    sigma_f_mu_Pa: 60e6
  inclusion:
    E_mu_Pa: 4.0e11
    R_mu: 0.2
    alpha_mu_per_K: -1e-6
    density_kg_per_m3: 3900
    sigma_f_mu_Pa: inf
integrator:
  scheme: tchamwa_wielgosz
  phi: 1.05
  safety_factor_k: 6.283185307179586
  time_step_s: 1e-9
  local_damping: 0.1
temperature:
  initial_K: 300
stages:
  - dilatometry: {delta_T_K: 500, dT_per_iteration_K: 0.05, relax_iterations: 2000}
  - tensile: {displacement_per_iteration_m: 2e-11, max_strain: 2e-4, hold_iterations: 10}
  - relax: {iterations: 1000}
  - dilatometry: {delta_T_K: -400, dT_per_iteration_K: 0.1}
output:
  every_iterations: 50
)";

const std::string kMinimal = R"(name: minimal
sample:
  build: {elements: 8, box_side_m: 1e-3, radius_range: 0, solid_fraction: 0.5}
materials:
  matrix: {E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}
stages:
  - relax: {iterations: 1}
)";

// `text` with `from` (which must occur) replaced by `to`.
std::string edit(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.substr(0, pos) + to + text.substr(pos + from.size());
}

dem::Scenario parse(const std::string& text) { return parse_scenario(text, kOrigin, "."); }

// A temporary folder, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("thermodem-test-scenario-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

}  // namespace

TEST_CASE("scenario: a full scenario is read with every field", "[scenario]") {
  const dem::Scenario s = parse(kFull);
  CHECK(s.name == "free_expansion");
  CHECK(s.text == kFull);
  CHECK(s.file.empty());
  CHECK(s.seed == 7);
  CHECK(s.threads == 2);
  REQUIRE(s.sample.build);
  CHECK_FALSE(s.sample.load);
  CHECK(s.sample.build->elements == 10000);
  CHECK(s.sample.build->box_side_m == 2.2e-3);
  CHECK(s.sample.build->radius_range == 0.25);
  CHECK(s.sample.build->solid_fraction == 0.60);
  CHECK(s.sample.build->seed == 3);
  CHECK(s.sample.build->face_tolerance == 0.3);
  CHECK(s.sample.build->boundary == dem::PackingBoundary::walls);

  CHECK(s.matrix.name == "glass");
  CHECK(s.matrix.E_mu_Pa == 5.2e12);
  CHECK(s.matrix.R_mu == 0.1);
  CHECK(s.matrix.nu_mu == 0.25);
  CHECK(s.matrix.alpha_mu_per_K == 11.6e-6);
  CHECK(s.matrix.density_kg_per_m3 == 2570);
  CHECK(s.matrix.sigma_f_mu_Pa == 60e6);
  REQUIRE(s.inclusion);
  CHECK(s.inclusion->name == "inclusion");
  CHECK(s.inclusion->E_mu_Pa == 4.0e11);
  CHECK(s.inclusion->alpha_mu_per_K == -1e-6);
  CHECK(s.inclusion->nu_mu == 0.3);
  CHECK(std::isinf(s.inclusion->sigma_f_mu_Pa));

  CHECK(s.integrator.scheme == dem::Scheme::tchamwa_wielgosz);
  CHECK(s.integrator.phi == 1.05);
  CHECK(s.integrator.safety_factor_k == 6.283185307179586);
  REQUIRE(s.integrator.time_step_s);
  CHECK(*s.integrator.time_step_s == 1e-9);
  CHECK(s.integrator.local_damping == 0.1);
  CHECK(s.initial_temperature_K == 300);
  CHECK(s.output.every_iterations == 50);

  REQUIRE(s.stages.size() == 4);
  const auto& d = std::get<dem::DilatometryStage>(s.stages[0]);
  CHECK(d.delta_T_K == 500);
  CHECK(d.dT_per_iteration_K == 0.05);
  CHECK(d.relax_iterations == 2000);
  const auto& t = std::get<dem::TensileStage>(s.stages[1]);
  CHECK(t.displacement_per_iteration_m == 2e-11);
  CHECK(t.max_strain == 2e-4);
  CHECK(t.hold_iterations == 10);
  CHECK(std::get<dem::RelaxStage>(s.stages[2]).iterations == 1000);
  const auto& cool = std::get<dem::DilatometryStage>(s.stages[3]);
  CHECK(cool.delta_T_K == -400);
  CHECK(cool.relax_iterations == 0);
}

TEST_CASE("scenario: defaults are filled in", "[scenario]") {
  const dem::Scenario s = parse(kMinimal);
  CHECK(s.seed == 1);
  CHECK(s.threads == 0);
  REQUIRE(s.sample.build);
  CHECK(s.sample.build->seed == 1);
  CHECK(s.sample.build->face_tolerance == 0.25);
  CHECK(s.sample.build->boundary == dem::PackingBoundary::periodic);
  CHECK(s.matrix.name == "matrix");
  CHECK(s.matrix.nu_mu == 0.3);
  CHECK(std::isinf(s.matrix.sigma_f_mu_Pa));
  CHECK_FALSE(s.inclusion);
  CHECK(s.integrator.scheme == dem::Scheme::velocity_verlet);
  CHECK(s.integrator.phi == 1.0);
  CHECK(s.integrator.safety_factor_k == 6.283185307179586);
  CHECK_FALSE(s.integrator.time_step_s);
  CHECK(s.integrator.local_damping == 0.3);  // not the engine's 0: quasi-static tests
  CHECK(s.initial_temperature_K == 293.15);
  CHECK(s.output.every_iterations == 100);

  // The packing seed defaults to the top-level seed, wherever that is written.
  const dem::Scenario seeded = parse(kMinimal + "seed: 42\n");
  CHECK(seeded.seed == 42);
  CHECK(seeded.sample.build->seed == 42);
  // Empty optional sections are allowed.
  CHECK_NOTHROW(parse(kMinimal + "integrator:\noutput: {}\n"));
  // Integers may be written in exponent form; sigma_f may be the string "inf".
  const dem::Scenario alt = parse(edit(edit(kMinimal, "elements: 8", "elements: 1e4"),
                                       "density_kg_per_m3: 1000",
                                       "density_kg_per_m3: 1000, sigma_f_mu_Pa: \"inf\""));
  CHECK(alt.sample.build->elements == 10000);
  CHECK(std::isinf(alt.matrix.sigma_f_mu_Pa));
}

TEST_CASE("scenario: unknown keys are errors that list the allowed keys", "[scenario]") {
  CHECK_THROWS_WITH(parse(edit(kFull, "    R_mu: 0.1\n", "    R_mu: 0.1\n    E_Pa: 1\n")),
                    Contains(kOrigin) && Contains("materials.matrix.E_Pa: unknown key") &&
                        Contains("E_mu_Pa, R_mu"));
  CHECK_THROWS_WITH(parse(kFull + "colour: red\n"),
                    Contains(kOrigin) && Contains("colour: unknown key") && Contains("stages"));
  CHECK_THROWS_WITH(parse(edit(kFull, "max_strain:", "max_strian:")),
                    Contains(kOrigin) && Contains("stages[1].tensile.max_strian"));
  CHECK_THROWS_WITH(parse(edit(kFull, "- relax:", "- compress:")),
                    Contains(kOrigin) && Contains("stages[2].compress") && Contains("relax"));
  CHECK_THROWS_WITH(parse(edit(kFull, "  initial_K: 300", "  initial_K: 300\n  final_K: 3")),
                    Contains(kOrigin) && Contains("temperature.final_K"));
  CHECK_THROWS_WITH(parse(edit(kFull, "    seed: 3\n", "    seed: 3\n    seed: 4\n")),
                    Contains(kOrigin) && Contains("sample.build.seed is given twice"));
}

TEST_CASE("scenario: wrong types are errors", "[scenario]") {
  CHECK_THROWS_WITH(parse(edit(kFull, "E_mu_Pa: 5.2e12", "E_mu_Pa: abc")),
                    Contains(kOrigin) && Contains("materials.matrix.E_mu_Pa must be a number") &&
                        Contains("got abc"));
  CHECK_THROWS_WITH(parse(edit(kFull, "E_mu_Pa: 5.2e12", "E_mu_Pa: \"5.2e12\"")),
                    Contains(kOrigin) && Contains("materials.matrix.E_mu_Pa must be a number") &&
                        Contains("got \"5.2e12\""));
  CHECK_THROWS_WITH(parse(edit(kFull, "local_damping: 0.1", "local_damping: [0.1]")),
                    Contains(kOrigin) && Contains("integrator.local_damping") && Contains("a list"));
  CHECK_THROWS_WITH(parse(edit(kMinimal, "materials:\n  matrix:", "materials:\n  - matrix:")),
                    Contains(kOrigin) && Contains("materials must be a map") && Contains("a list"));
  CHECK_THROWS_WITH(parse(edit(kFull, "elements: 10000", "elements: 2.5")),
                    Contains(kOrigin) && Contains("sample.build.elements must be an integer") &&
                        Contains("got 2.5"));
  CHECK_THROWS_WITH(parse(edit(kFull, "threads: 2", "threads: true")),
                    Contains(kOrigin) && Contains("threads must be an integer"));
  CHECK_THROWS_WITH(parse(edit(kFull, "stages:\n", "stages:\n  - relax\n")),
                    Contains(kOrigin) && Contains("stages[0] must be a map with one key"));
  CHECK_THROWS_WITH(parse(edit(kFull, "name: free_expansion", "name: {a: 1}")),
                    Contains(kOrigin) && Contains("name must be a string"));
  CHECK_THROWS_WITH(parse(edit(kFull, "scheme: tchamwa_wielgosz", "scheme: leapfrog")),
                    Contains(kOrigin) && Contains("integrator.scheme must be one of") &&
                        Contains("velocity_verlet") && Contains("got leapfrog"));
  CHECK_THROWS_WITH(parse(edit(kFull, "R_mu: 0.1", "R_mu:")),
                    Contains(kOrigin) && Contains("materials.matrix.R_mu") && Contains("null"));
}

TEST_CASE("scenario: negative sizes are errors", "[scenario]") {
  CHECK_THROWS_WITH(parse(edit(kFull, "E_mu_Pa: 5.2e12", "E_mu_Pa: -3")),
                    Contains("scenarios/x.yaml: materials.matrix.E_mu_Pa must be > 0, got -3"));
  CHECK_THROWS_WITH(parse(edit(kFull, "box_side_m: 2.2e-3", "box_side_m: -2.2e-3")),
                    Contains(kOrigin) && Contains("sample.build.box_side_m must be > 0") &&
                        Contains("got -2.2e-3"));
  CHECK_THROWS_WITH(parse(edit(kFull, "elements: 10000", "elements: -10")),
                    Contains(kOrigin) && Contains("sample.build.elements must be an integer >= 8"));
  CHECK_THROWS_WITH(parse(edit(kFull, "displacement_per_iteration_m: 2e-11",
                               "displacement_per_iteration_m: -2e-11")),
                    Contains(kOrigin) && Contains("stages[1].tensile.displacement_per_iteration_m"));
  CHECK_THROWS_WITH(parse(edit(kFull, "seed: 7", "seed: -1")),
                    Contains(kOrigin) && Contains("seed must be an unsigned integer"));
}

TEST_CASE("scenario: out-of-range values are errors", "[scenario]") {
  const auto bad = [](const std::string& from, const std::string& to, const std::string& path,
                      const std::string& expected) {
    CHECK_THROWS_WITH(parse(edit(kFull, from, to)),
                      Contains(kOrigin) && Contains(path) && Contains(expected));
  };
  bad("R_mu: 0.1", "R_mu: 2.5", "materials.matrix.R_mu must be in (0, 2], got 2.5", "");
  bad("nu_mu: 0.25", "nu_mu: 0.5", "materials.matrix.nu_mu", "in (-1, 0.5)");
  bad("alpha_mu_per_K: 11.6e-6", "alpha_mu_per_K: .inf", "materials.matrix.alpha_mu_per_K",
      "finite");
  bad("sigma_f_mu_Pa: 60e6", "sigma_f_mu_Pa: 0", "materials.matrix.sigma_f_mu_Pa", "\"inf\"");
  bad("radius_range: 0.25", "radius_range: 1", "sample.build.radius_range", "in [0, 1)");
  bad("solid_fraction: 0.60", "solid_fraction: 0.8", "sample.build.solid_fraction",
      "in (0, 0.74)");
  bad("face_tolerance: 0.3", "face_tolerance: 0", "sample.build.face_tolerance", "> 0");
  bad("boundary: walls", "boundary: open", "sample.build.boundary", "walls");
  bad("boundary: walls", "boundary: open", "sample.build.boundary", "periodic");
  bad("safety_factor_k: 6.283185307179586", "safety_factor_k: 6.28",
      "integrator.safety_factor_k", "2*pi");
  bad("phi: 1.05", "phi: 0.9", "integrator.phi", ">= 1");
  bad("local_damping: 0.1", "local_damping: 1", "integrator.local_damping", "in [0, 1)");
  bad("time_step_s: 1e-9", "time_step_s: 0", "integrator.time_step_s", "> 0");
  bad("threads: 2", "threads: -1", "threads", "in [0, 4096]");
  bad("threads: 2", "threads: 4097", "threads must be an integer in [0, 4096], got 4097", "");
  bad("initial_K: 300", "initial_K: 0", "temperature.initial_K", "> 0");
  bad("every_iterations: 50", "every_iterations: 0", "output.every_iterations", ">= 1");
  bad("delta_T_K: 500", "delta_T_K: 0", "stages[0].dilatometry.delta_T_K", "non-zero");
  bad("dT_per_iteration_K: 0.05", "dT_per_iteration_K: -0.05",
      "stages[0].dilatometry.dT_per_iteration_K", "> 0");
  bad("delta_T_K: -400", "delta_T_K: -900", "stages[3].dilatometry.delta_T_K", "> 0 K");
  bad("iterations: 1000", "iterations: 0", "stages[2].relax.iterations", ">= 1");
  bad("max_strain: 2e-4", "max_strain: 0", "stages[1].tensile.max_strain", "> 0");
}

TEST_CASE("scenario: missing required keys are errors", "[scenario]") {
  const auto missing = [](const std::string& text, const std::string& path) {
    CHECK_THROWS_WITH(parse(text), Contains(kOrigin) && Contains(path + " is required"));
  };
  missing(edit(kFull, "name: free_expansion\n", ""), "name");
  missing(edit(kFull, "    R_mu: 0.1\n", ""), "materials.matrix.R_mu");
  missing(edit(kFull, "    alpha_mu_per_K: -1e-6\n", ""), "materials.inclusion.alpha_mu_per_K");
  missing(edit(kFull, "max_strain: 2e-4, ", ""), "stages[1].tensile.max_strain");
  missing(edit(kMinimal, "  - relax: {iterations: 1}", "  - relax: {}"), "stages[0].relax.iterations");
  missing(edit(kMinimal, "  matrix: {", "  inclusion: {"), "materials.matrix");
  missing(edit(kMinimal, "sample:\n  build: {elements: 8, box_side_m: 1e-3, radius_range: 0, "
                         "solid_fraction: 0.5}\n",
               ""),
          "sample");
  missing(kMinimal.substr(0, kMinimal.find("stages:")), "stages");
  CHECK_THROWS_WITH(parse(edit(kMinimal, "  - relax: {iterations: 1}\n", "") + "  []\n"),
                    Contains(kOrigin) && Contains("stages must list at least one stage"));
  CHECK_THROWS_WITH(parse(edit(kMinimal, "  build:", "  load: a.h5\n  build:")),
                    Contains(kOrigin) && Contains("sample must have exactly one of build, load"));
  CHECK_THROWS_WITH(parse(""), Contains(kOrigin) && Contains("empty"));
}

TEST_CASE("scenario: a sample file to load must exist", "[scenario]") {
  TempDir dir("load");
  const std::string text = edit(kMinimal,
                                "  build: {elements: 8, box_side_m: 1e-3, radius_range: 0, "
                                "solid_fraction: 0.5}",
                                "  load: samples/s.h5");
  write_text(dir.path / "x.yaml", text);
  const std::string origin = (dir.path / "x.yaml").string();
  CHECK_THROWS_WITH(dem::read_scenario(dir.path / "x.yaml"),
                    Contains(origin) && Contains("sample.load") && Contains("samples/s.h5") &&
                        Contains("not found"));

  fs::create_directories(dir.path / "samples");
  write_text(dir.path / "samples" / "s.h5", "placeholder");
  const dem::Scenario s = dem::read_scenario(dir.path / "x.yaml");
  CHECK(s.file == dir.path / "x.yaml");
  CHECK(s.text == text);
  CHECK_FALSE(s.sample.build);
  REQUIRE(s.sample.load);
  CHECK(*s.sample.load == dir.path / "samples" / "s.h5");
}

TEST_CASE("scenario: YAML syntax errors are reported with the line", "[scenario]") {
  const std::string text = "name: x\nseed: 1\nsample: [1, 2\nthreads: 0\n";
  CHECK_THROWS_WITH(parse(text), Contains(kOrigin) && Contains("YAML syntax error at line"));
  CHECK_THROWS_WITH(parse("name: x\nseed: 1\n  threads: 0\n"),
                    Contains(kOrigin) && Contains("YAML syntax error at line 3"));
}

// Found by tests/fuzz/fuzz_scenario: yaml-cpp 0.7's LoadAll loops forever (memory growing) on a
// token that starts no node where a document starts; the reader names it as a syntax error.
TEST_CASE("scenario: a stray ',' where a document starts is a syntax error, not a hang", "[scenario]") {
  std::ifstream in(fs::path(THERMODEM_SOURCE_DIR) / "tests/fuzz/regressions/scenario/comma-at-document-start.yaml",
                   std::ios::binary);
  const std::string found((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(found.rfind(", The glass", 0) == 0);
  CHECK_THROWS_WITH(parse(found), Contains(kOrigin) && Contains("YAML syntax error at line 1, column 1") &&
                                      Contains("unexpected ','"));
  CHECK_THROWS_WITH(parse(","), Contains("YAML syntax error at line 1, column 1"));
  CHECK_THROWS_WITH(parse("name: x\n---\n,\n"), Contains("YAML syntax error at line 3, column 1"));
  CHECK_THROWS_WITH(parse("name: x\n---\nname: y\n"), Contains(kOrigin) && Contains("contains 2 YAML documents"));
  CHECK_THROWS_WITH(parse(""), Contains("the scenario is empty"));
}

TEST_CASE("scenario: a missing scenario file is an error naming it", "[scenario]") {
  const fs::path missing = fs::temp_directory_path() / "thermodem-no-such-scenario.yaml";
  CHECK_THROWS_WITH(dem::read_scenario(missing),
                    Contains(missing.string()) && Contains("not found"));
}

TEST_CASE("scenario: sample inclusions are read with defaults and checks", "[scenario]") {
  const std::string with_inclusion = edit(
      kMinimal, "materials:\n  matrix: {E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}\n",
      "materials:\n  matrix: {E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}\n"
      "  inclusion: {E_mu_Pa: 5e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 3900}\n");
  const auto with = [&](const std::string& inclusions) {
    return edit(with_inclusion, "sample:\n", "sample:\n  inclusions: " + inclusions + "\n");
  };
  // Absent: no inclusions.
  CHECK_FALSE(parse(kMinimal).sample.inclusions);

  // Every key.
  const dem::Scenario full = parse(with(
      "{volume_fraction: 0.45, mean_radius_m: 2.0e-4, radius_spread: 0.2, seed: 9, centred_single: false}"));
  REQUIRE(full.sample.inclusions);
  CHECK(full.sample.inclusions->volume_fraction == 0.45);
  CHECK(full.sample.inclusions->mean_radius_m == 2.0e-4);
  CHECK(full.sample.inclusions->radius_spread == 0.2);
  CHECK(full.sample.inclusions->seed == 9);
  CHECK_FALSE(full.sample.inclusions->centred_single);

  // Defaults: radius 250 um, spread 0.1, the top-level seed.
  const dem::Scenario defaults = parse(with("{volume_fraction: 0.3}") + "seed: 42\n");
  REQUIRE(defaults.sample.inclusions);
  CHECK(defaults.sample.inclusions->volume_fraction == 0.3);
  CHECK(defaults.sample.inclusions->mean_radius_m == 250e-6);
  CHECK(defaults.sample.inclusions->radius_spread == 0.1);
  CHECK(defaults.sample.inclusions->seed == 42);
  CHECK_FALSE(defaults.sample.inclusions->centred_single);

  // centred_single needs no volume_fraction.
  const dem::Scenario single = parse(with("{centred_single: true, mean_radius_m: 3e-4}"));
  REQUIRE(single.sample.inclusions);
  CHECK(single.sample.inclusions->centred_single);
  CHECK(single.sample.inclusions->mean_radius_m == 3e-4);

  // Works with a loaded sample too (the key sits beside load).
  TempDir dir("inclusions");
  write_text(dir.path / "s.h5", "placeholder");
  const std::string loaded = edit(with("{volume_fraction: 0.15}"),
                                  "  build: {elements: 8, box_side_m: 1e-3, radius_range: 0, "
                                  "solid_fraction: 0.5}",
                                  "  load: s.h5");
  write_text(dir.path / "x.yaml", loaded);
  const dem::Scenario l = dem::read_scenario(dir.path / "x.yaml");
  REQUIRE(l.sample.load);
  REQUIRE(l.sample.inclusions);
  CHECK(l.sample.inclusions->volume_fraction == 0.15);

  // Errors name the key path.
  CHECK_THROWS_WITH(parse(with("{volume_fraction: 0.3, colour: red}")),
                    Contains(kOrigin) && Contains("sample.inclusions.colour: unknown key") &&
                        Contains("volume_fraction"));
  CHECK_THROWS_WITH(parse(with("{mean_radius_m: 2e-4}")),
                    Contains(kOrigin) && Contains("sample.inclusions.volume_fraction is required"));
  CHECK_THROWS_WITH(parse(with("{volume_fraction: 0.7}")),
                    Contains(kOrigin) && Contains("sample.inclusions.volume_fraction must be in [0, 0.6]") &&
                        Contains("got 0.7"));
  CHECK_THROWS_WITH(parse(with("{volume_fraction: -0.1}")),
                    Contains(kOrigin) && Contains("sample.inclusions.volume_fraction"));
  CHECK_THROWS_WITH(parse(with("{volume_fraction: 0.3, mean_radius_m: 0}")),
                    Contains(kOrigin) && Contains("sample.inclusions.mean_radius_m must be > 0"));
  CHECK_THROWS_WITH(parse(with("{volume_fraction: 0.3, radius_spread: 1}")),
                    Contains(kOrigin) && Contains("sample.inclusions.radius_spread must be in [0, 1)"));
  CHECK_THROWS_WITH(parse(with("{volume_fraction: 0.3, seed: -2}")),
                    Contains(kOrigin) && Contains("sample.inclusions.seed must be an unsigned integer"));
  CHECK_THROWS_WITH(parse(with("{centred_single: yes please}")),
                    Contains(kOrigin) && Contains("sample.inclusions.centred_single") &&
                        Contains("true") && Contains("got yes please"));
  CHECK_THROWS_WITH(parse(with("0.3")),
                    Contains(kOrigin) && Contains("sample.inclusions must be a map"));

  // Inclusions that place anything need the inclusion material.
  const auto without = [&](const std::string& inclusions) {
    return edit(kMinimal, "sample:\n", "sample:\n  inclusions: " + inclusions + "\n");
  };
  CHECK_THROWS_WITH(parse(without("{volume_fraction: 0.3}")),
                    Contains(kOrigin) && Contains("materials.inclusion is required"));
  CHECK_THROWS_WITH(parse(without("{centred_single: true}")),
                    Contains(kOrigin) && Contains("materials.inclusion is required"));
  // A zero fraction places none: no inclusion material needed.
  CHECK_NOTHROW(parse(without("{volume_fraction: 0}")));
}

TEST_CASE("scenario: a material file reads on its own as it does under file:", "[scenario]") {
  const fs::path glass = fs::path(THERMODEM_SOURCE_DIR) / "scenarios" / "materials" / "glass.yaml";
  const dem::Material alone = dem::read_material_file(glass);
  const dem::Scenario s = parse_scenario(
      "name: m\nsample: {build: {elements: 100, box_side_m: 1.0e-3}}\nmaterials: {matrix: {file: '" + glass.string() +
          "'}}\nstages: [{relax: {iterations: 1}}]\n",
      "inline", fs::current_path());
  CHECK(alone.name == s.matrix.name);
  CHECK(alone.E_mu_Pa == s.matrix.E_mu_Pa);
  CHECK(alone.R_mu == s.matrix.R_mu);
  CHECK(alone.sigma_f_mu_Pa == s.matrix.sigma_f_mu_Pa);
  CHECK(alone.alpha_mu_per_K == s.matrix.alpha_mu_per_K);

  const fs::path dir = fs::temp_directory_path() / ("thermodem-material-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "material: {name: x, E_mu_Pa: -1, R_mu: 0.1, alpha_mu_per_K: 1e-6, "
                                     "density_kg_per_m3: 2000}\n";
  CHECK_THROWS_WITH(dem::read_material_file(dir / "bad.yaml"), Contains("bad.yaml") && Contains("E_mu_Pa"));
  CHECK_THROWS_WITH(dem::read_material_file(dir / "none.yaml"), Contains("none.yaml") && Contains("not found"));
  fs::remove_all(dir);
}

TEST_CASE("scenario: a schedule stage's ramp and relaxation keys", "[scenario]") {
  const std::string with = edit(kMinimal, "stages:", R"(stages:
  - schedule: {points: [[0, 300], [10, 290]], master_step_s: 5, max_dT_per_iteration_K: 0.1,
               relaxation: every_step, relax_sigma_tolerance_Pa: 50, relax_eps_tolerance: 1e-11,
               relax_max_iterations: 123}
  - schedule: {points: [[0, 290], [10, 300]]})");
  const dem::Scenario s = parse(with);
  REQUIRE(s.stages.size() >= 2);
  const auto& a = std::get<dem::ScheduleStage>(s.stages[0]).stepper;
  CHECK(a.max_dT_per_iteration_K == 0.1);
  CHECK(a.relaxation == dem::Relaxation::every_step);
  CHECK(a.relax_sigma_tolerance_Pa == 50);
  CHECK(a.relax_eps_tolerance == 1e-11);
  CHECK(a.relax_max_iterations == 123);
  const auto& b = std::get<dem::ScheduleStage>(s.stages[1]).stepper;  // the stepper's defaults
  const dem::StepperSettings defaults;
  CHECK(b.relaxation == defaults.relaxation);
  CHECK(b.relax_sigma_tolerance_Pa == defaults.relax_sigma_tolerance_Pa);
  CHECK(b.relax_eps_tolerance == defaults.relax_eps_tolerance);
  CHECK(b.relax_max_iterations == defaults.relax_max_iterations);
  const auto bad = [&](const std::string& from, const std::string& to, const std::string& expected) {
    CHECK_THROWS_WITH(parse(edit(with, from, to)), Contains(kOrigin) && Contains(expected));
  };
  bad("relaxation: every_step", "relaxation: kinetic", "stages[0].schedule.relaxation");
  bad("relaxation: every_step", "relaxation: kinetic", "every_step");
  bad("relax_sigma_tolerance_Pa: 50", "relax_sigma_tolerance_Pa: 0", "stages[0].schedule.relax_sigma_tolerance_Pa");
  bad("relax_eps_tolerance: 1e-11", "relax_eps_tolerance: -1", "stages[0].schedule.relax_eps_tolerance");
  bad("relax_max_iterations: 123", "relax_kinetic_ratio: 1e-3",
      "stages[0].schedule.relax_kinetic_ratio is no longer read");
}

// Found by fuzz_overrides (tests/fuzz/regressions/overrides/huge-list-index.txt): an index
// beyond `long` threw std::out_of_range from std::stol, past the reader's one refusal.
TEST_CASE("scenario: an override's list index that is malformed or beyond any list names the override", "[scenario]") {
  const std::string text = "stages:\n  - dilatometry: {delta_T_K: -10}\n";
  const auto refusal = [&](const std::string& assignment) {
    try {
      dem::apply_overrides(text, {assignment}, kOrigin);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK_THAT(refusal("stages[088888888888888888888888888].dilatometry.delta_T_K=-5"),
             Contains("override 'stages[088888888888888888888888888]") && Contains("is too large"));
  CHECK_THAT(refusal("stages[-1].dilatometry.delta_T_K=-5"), Contains("bad list index"));
  CHECK_THAT(refusal("stages[x].dilatometry.delta_T_K=-5"), Contains("bad list index"));
  CHECK_THAT(refusal("stages[1].dilatometry.delta_T_K=-5"), Contains("no list element [1]"));
  CHECK_THAT(dem::apply_overrides(text, {"stages[0].dilatometry.delta_T_K=-5"}, kOrigin), Contains("-5"));
}

TEST_CASE("the failure section: rule and nonlocal_radius_m", "[scenario][failure]") {
  using dem::FailureRule;
  CHECK(parse(kMinimal).failure_rule == FailureRule::paper);
  CHECK(parse(kMinimal + "failure: {rule: paper}\n").failure_rule == FailureRule::paper);
  const dem::Scenario s = parse(kMinimal + "failure: {rule: nonlocal, nonlocal_radius_m: 2.5e-4}\n");
  CHECK(s.failure_rule == FailureRule::nonlocal);
  CHECK(s.nonlocal_radius_m == 2.5e-4);
  CHECK_THROWS_WITH(parse(kMinimal + "failure: {rule: nonlocal}\n"), Contains("failure.nonlocal_radius_m is required"));
  CHECK_THROWS_WITH(parse(kMinimal + "failure: {nonlocal_radius_m: 2.5e-4}\n"), Contains("rule: nonlocal"));
  CHECK_THROWS_WITH(parse(kMinimal + "failure: {rule: nonlocal, nonlocal_radius_m: 0}\n"),
                    Contains("failure.nonlocal_radius_m"));
  CHECK_THROWS_WITH(parse(kMinimal + "failure: {rule: local}\n"), Contains("failure.rule"));
}
