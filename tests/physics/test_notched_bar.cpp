// The notched bar (docs/notched-bar.md) in small: a pre-cut single-edge notch lowers the
// tensile test's peak load below what the ligament alone could carry.
#include "support/small_sample.hpp"
#include "thermodem/builder/notch.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace dem;

namespace {

// A destructive tensile test of `g` in the calibrated glass, on one thread; the faces move at
// the strain rate per iteration of the calibration's destructive tests (1e-10 m per face on
// the 2.2 mm cube).
TensileResult pull_to_failure(const SampleGeometry& g) {
  const Material glass =
      read_material_file(std::filesystem::path(THERMODEM_SOURCE_DIR) / "scenarios/materials/glass.yaml");
  EngineSettings es;
  es.integrator.local_damping = 0.3;
  es.threads = 1;
  Engine e(g, {glass}, es);
  TensileStage st;
  st.displacement_per_iteration_m = 1e-10 * (g.box_max.x() - g.box_min.x()) / 2.2e-3;
  st.max_strain = 5e-3;
  return run_tensile(e, st);
}

}  // namespace

TEST_CASE("a notched glass sample fails at a lower load than its ligament alone would carry", "[notch][physics]") {
  // The unnotched sample fails at F0. With a notch a deep in a sample W wide, a uniform stress
  // over the ligament would carry (1 - a / W) F0 at most; the notch's stress concentration
  // only lowers that. LEFM (docs/notched-bar.md) puts the notched load far below it.
  const SampleGeometry& intact = testing::small_packed_sample();  // the 1 mm cube
  const double W = intact.box_max.y() - intact.box_min.y();
  NotchSpec n;
  n.normal_axis = 0;
  n.position_m = 0.5 * (intact.box_min.x() + intact.box_max.x());
  n.face = Face::y_minus;
  n.depth_m = 0.3 * W;
  SampleGeometry notched = intact;
  REQUIRE(cut_notch(notched, n).cut_bonds > 0);
  const TensileResult plain = pull_to_failure(intact);
  const TensileResult cut = pull_to_failure(notched);
  REQUIRE(plain.failed);
  REQUIRE(cut.failed);
  CHECK(cut.peak_force_N < (1.0 - n.depth_m / W) * plain.peak_force_N);
}
