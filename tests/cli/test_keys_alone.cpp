// A scenario written from `thermodem keys` alone: its defaults give the quasi-static
// physics (integrator.local_damping 0.3, as every bundled scenario), and the same scenario
// undamped (the default before) is caught by the physics guards, whose warnings name the key.
#include "support/cli.hpp"
#include "support/two_phase_500.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace dem::testing;
using Catch::Contains;
using nlohmann::json;

namespace {

// The required keys and the stages of a short cycle: a two-phase sample (30 % alumina in the
// calibrated glass) cooled 450 -> 20 C through the Stepper, then a frozen tensile test. Undamped,
// the cooling's cracks leave the sample ringing: vibration 0.27 of its elastic energy at the end
// of the cooling, 0.22 at the end of the tensile test, whose secant E_M falls 23 % below its fit.
// Damped (the default), 0.004 and 4e-6.
const std::string kKeysAlone = two_phase_500_scenario("keys_alone") + R"(  - schedule: {points: [[0, 723.15], [4300, 293.15]]}
  - tensile: {displacement_per_iteration_m: 2.0e-11, max_strain: 1.0e-4, frozen: true}
)";

json run_keys_alone(const std::string& name, const std::string& sets, CliResult& r) {
  const auto dir = scratch_dir(name);
  write_text(dir / "keys.yaml", kKeysAlone);
  r = run_cli("run keys.yaml --out res --threads 1 " + sets, dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(slurp(dir / "res" / "summary.json"));
}

}  // namespace

TEST_CASE("keys alone: the defaults give a quasi-static cycle", "[cli][guards]") {
  CliResult r;
  const json s = run_keys_alone("keys-alone", "", r);
  // No stage ends vibrating (the guard's threshold 0.05; damped, the ends lie at 0.004 and 4e-6).
  for (const json& w : s["warnings"]) CHECK(w["quantity"] != "kinetic_strain_ratio");
  // The small damaged sample's secant and fitted E_M agree to within the 10 % of the guard.
  const json& t = s["stages"][1];
  CHECK(t["E_M_Pa"].get<double>() == Approx(t["E_M_fit_Pa"].get<double>()).epsilon(0.1));
}

TEST_CASE("keys alone undamped: the guards warn, naming integrator.local_damping", "[cli][guards]") {
  CliResult r;
  const json s = run_keys_alone("keys-alone-undamped", "--set integrator.local_damping=0", r);
  REQUIRE(s["warnings"].is_array());
  REQUIRE_FALSE(s["warnings"].empty());
  bool cooling = false, tensile = false;
  for (const json& w : s["warnings"]) {
    // The undamped cooling's cracking is not quasi-static either; that guard names the rate's keys.
    if (w["quantity"] == "cracking_kinetic_ratio") continue;
    CHECK_THAT(w["message"].get<std::string>(), Contains("raise integrator.local_damping (0 here"));
    cooling = cooling || (w["stage_type"] == "schedule" && w["quantity"] == "kinetic_strain_ratio");
    tensile = tensile || (w["stage_type"] == "tensile" && w["quantity"] == "E_M_fit_mismatch");
  }
  CHECK(cooling);
  CHECK(tensile);
  CHECK_THAT(r.err, Contains("thermodem: warning: stage 1 (tensile)"));
}
