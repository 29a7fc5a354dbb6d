// Every bundled scenario runs under ctest, the validation ones in a short variant (smaller
// sample, fewer iterations through --set), and their summaries carry the expected physics.
#include "support/cli.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace dem::testing;
using Catch::Contains;
using nlohmann::json;

namespace {

// `warned`: the guard quantities the scenario is expected to warn of (each once), none by default.
json run_scenario(const std::string& name, const std::string& args, const std::vector<std::string>& warned = {}) {
  const auto dir = scratch_dir(name);
  const CliResult r = run_cli("run " + args + " --out res", dir);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const std::string header = slurp(dir / "res" / "timeseries.csv").substr(0, 400);
  CHECK_THAT(header, Contains("T [K]") && Contains("sigma_xx [Pa]") && Contains("eps_xx [1]"));
  const json summary = json::parse(slurp(dir / "res" / "summary.json"));
  // No physics guard doubts a bundled scenario (docs/reliability.md, "Physics guards") but of `warned`.
  std::vector<std::string> quantities;
  for (const json& w : summary["warnings"]) quantities.push_back(w["quantity"].get<std::string>());
  CHECK(quantities == warned);
  return summary;
}

const std::string kValidation = THERMODEM_SOURCE_DIR "/scenarios/validation/";

}  // namespace

TEST_CASE("the bundled default cools a two-phase sample that cracks and softens", "[cli][scenario][slow]") {
  // Its cooling at the paper's 0.05 K per iteration cracks faster than the sample relaxes: the
  // guard of a damaged ramp that is not quasi-static warns (docs/paper-reproduction.md, the rate study).
  const json s = run_scenario("default", "", {"cracking_kinetic_ratio"});
  CHECK(s["name"] == "default");
  CHECK(s["elements"] == 2000);
  CHECK(s["volume_fraction"].get<double>() == Approx(0.30).margin(1e-6));
  // Cracks start during the cooling (section 7), not at its start ...
  REQUIRE(s["broken_bonds"].get<long>() > 0);
  const json& cooling = s["stages"][0];
  CHECK(cooling["first_break_T_K"].get<double>() < 723.15 - 10.0);
  // ... and bend the strain-temperature curve: the damaged-range CTE is the lower one.
  CHECK(s["alpha_M_per_K"]["mean"].get<double>() < s["alpha_M_undamaged_per_K"]["mean"].get<double>());
  // The frozen damaged sample is softer than the lower Hashin-Shtrikman bound (Figure 15).
  CHECK(s["E_M_Pa"].get<double>() < s["E_lower_Pa"].get<double>());
  CHECK(s.contains("selsing_pressure_Pa"));
  // No other physics guard doubts it (docs/reliability.md): its windows lie inside the cooling,
  // its relaxation ends at a residual force ratio far below 0.05, nothing flies off. Its K / U
  // after the first break averages above guards.cracking_kinetic_ratio, and the warning names the
  // keys that make the cooling slower.
  CHECK(cooling["cracking_kinetic_ratio"]["mean"].get<double>() > 2e-3);
  CHECK_THAT(s["warnings"][0]["message"].get<std::string>(), Contains("stages[0].dilatometry.rate_control"));
}

TEST_CASE("free_expansion, short: alpha_M = alpha_mu within 1 percent on each axis", "[cli][scenario][slow]") {
  const json s = run_scenario("free-expansion", kValidation + "free_expansion.yaml --set sample.build.elements=1500 "
                              "--set sample.build.box_side_m=1.0e-3 --set sample.build.solid_fraction=0.58 "
                              "--set 'stages[0].dilatometry.delta_T_K=100'");
  for (const char* a : {"x", "y", "z"}) CHECK(s["alpha_M_per_K"][a].get<double>() == Approx(7.6e-6).epsilon(0.01));
  CHECK(s["stages"][0]["residual_force_ratio"].get<double>() < 1e-3);
}

TEST_CASE("tensile_glass, short: E_M and nu_M near the paper's glass", "[cli][scenario][slow]") {
  const json s = run_scenario("tensile", kValidation + "tensile_glass.yaml --set sample.build.elements=2000 "
                              "--set sample.build.box_side_m=1.2866e-3 --set 'stages[0].tensile.max_strain=1.0e-4'");
  CHECK(s["E_M_Pa"].get<double>() == Approx(72e9).epsilon(0.10));
  CHECK(s["nu_M"].get<double>() == Approx(0.23).margin(0.03));
  CHECK(s["stages"][0]["E_M_fit_Pa"].get<double>() == Approx(s["E_M_Pa"].get<double>()).epsilon(0.05));
}

TEST_CASE("undamaged_vf30, short: a cooled two-phase sample lies between its phases", "[cli][scenario][slow]") {
  const json s = run_scenario("undamaged", kValidation + "undamaged_vf30.yaml --set sample.build.elements=2000 "
                              "--set sample.build.box_side_m=1.2866e-3 --set 'stages[0].dilatometry.delta_T_K=-100' "
                              "--set 'stages[0].dilatometry.fits[0].to_K=623.15'");
  CHECK(s["broken_bonds"] == 0);
  CHECK(s["volume_fraction"].get<double>() == Approx(0.30).margin(0.01));
  // A composite's modulus and CTE lie between those of its phases (the calibrated glass and
  // alumina give 72 and 340 GPa, 11.6e-6 and 7.6e-6 /K).
  CHECK(s["E_M_Pa"].get<double>() > 72e9);
  CHECK(s["E_M_Pa"].get<double>() < 340e9);
  CHECK(s["alpha_M_per_K"]["mean"].get<double>() < 11.6e-6);
  CHECK(s["alpha_M_per_K"]["mean"].get<double>() > 7.6e-6);
  CHECK(s["E_lower_Pa"].get<double>() < s["E_upper_Pa"].get<double>());
  CHECK(s.contains("selsing_pressure_Pa"));
}

TEST_CASE("selsing: the inclusion's mean hydrostatic stress is -p of eq. (2) within 10 percent", "[cli][scenario][selsing][slow]") {
  // The committed scenario as it is (10,000 elements, one inclusion, cooled by 430 K).
  const json s = run_scenario("selsing", kValidation + "selsing.yaml");
  CHECK(s["inclusions"] == 1);
  CHECK(s["volume_fraction"].get<double>() <= 0.02);
  CHECK(s["broken_bonds"] == 0);
  // Selsing's pressure, eq. (2), from the Table 1 phases (glass matrix m, alumina sphere i):
  // p = (alpha_m - alpha_i) dT / ((1 + nu_m) / (2 E_m) + (1 - 2 nu_i) / E_i).
  const double E_m = 72e9, nu_m = 0.23, alpha_m = 11.6e-6;
  const double E_i = 340e9, nu_i = 0.24, alpha_i = 7.6e-6;
  const double dT = 723.15 - 293.15;
  const double p = (alpha_m - alpha_i) * dT / ((1 + nu_m) / (2 * E_m) + (1 - 2 * nu_i) / E_i);
  CHECK(s["selsing_pressure_Pa"].get<double>() == Approx(p).epsilon(1e-12));
  const double sigma_h = s["inclusion_hydrostatic_stress_Pa"].get<double>();
  INFO("inclusion mean hydrostatic stress " << sigma_h << " Pa, -p = " << -p << " Pa");
  CHECK(sigma_h == Approx(-p).epsilon(0.10));
}

TEST_CASE("damaged_objective_vf30, short: the softening rule cracks a controlled cooling without a rate warning", "[cli][scenario][slow]") {
  // 2,000 elements, cooled to 200 C: past the first breaks (near 360 C at 10,000 elements), with
  // the fits' windows moved inside the shorter cooling.
  const json s = run_scenario("damaged-objective", kValidation + "damaged_objective_vf30.yaml "
                              "--set sample.build.elements=2000 --set sample.build.box_side_m=1.2866e-3 "
                              "--set 'stages[0].dilatometry.delta_T_K=-250' "
                              "--set 'stages[0].dilatometry.fits[0].to_K=473.15' "
                              "--set 'stages[0].dilatometry.fits[2].to_K=473.15'");
  CHECK(s["failure_rule"] == "softening");
  CHECK(s["volume_fraction"].get<double>() == Approx(0.30).margin(0.01));
  // Bonds entered the law, some of them all the way to d = 1; only broken ones count in S_c.
  CHECK(s["softening_bonds"].get<long>() > 0);
  REQUIRE(s["broken_bonds"].get<long>() > 0);
  CHECK(s["crack_area_density_per_m"].get<double>() > 0);
  // The rate controller keeps K / U after the first break below the guard's threshold (no
  // warning above), and the cracks bend the strain-temperature curve: the damaged-range CTE is
  // the lower one.
  const json& cooling = s["stages"][0];
  CHECK(cooling["cracking_kinetic_ratio"]["mean"].get<double>() < 2e-3);
  CHECK(s["alpha_M_damaged_per_K"]["mean"].get<double>() < s["alpha_M_undamaged_per_K"]["mean"].get<double>());
}

TEST_CASE("notched_bar, short: the notch is cut before loading and the sample fails from it", "[cli][scenario][notch][slow]") {
  // At 2,000 elements the notch grows before the peak enough to bend sigma_xx(eps_xx) away from
  // its fit by more than guards.modulus_fit_mismatch: a notched sample's E_M is no material
  // modulus, so that guard is off here (it stays on in the scenario).
  const json s = run_scenario("notched-bar", kValidation + "notched_bar.yaml --set sample.build.elements=2000 "
                              "--set guards.modulus_fit_mismatch=inf");
  const json& notch = s["notch"];
  CHECK(notch["precut_bonds"].get<long>() > 0);
  // The cut's facets tile its strip of the plane, up to the ragged edges.
  CHECK(notch["precut_facet_area_m2"].get<double>() > 0.5 * notch["nominal_area_m2"].get<double>());
  CHECK(notch["nominal_area_m2"].get<double>() == Approx(0.44e-3 * 2.2e-3).epsilon(1e-12));
  const json& pull = s["stages"][0];
  REQUIRE(pull["failed"] == true);
  CHECK(pull["peak_force_N"].get<double>() > 0);
  // The damage outputs count the growth alone: every broken bond broke in the test.
  CHECK(s["broken_bonds"] == pull["broken_bonds"]);
  CHECK(s["broken_bonds"].get<long>() > 0);
}

namespace {

const std::string kThermalShock = THERMODEM_SOURCE_DIR "/scenarios/thermal_shock/";
// critical_dT.yaml, a sweep file, is checked by ctest's sweep_file.critical_dT (`sweep --dry-run`).
// The quenches shortened: 2,000 elements, the shock for 0.1 s (the first break comes within
// 0.05 s at Biot 33, docs/thermal.md) and the cool-down in two steps.
const std::string kShortQuench = " --set sample.build.elements=2000 --set 'stages[0].thermal.duration_s=0.1' "
                                 "--set 'stages[1].thermal.duration_s=0.1'";

// The sample's volume and heat capacity: the box's, and rho c_p of each phase over its elements' share.
void check_thermal_totals(const json& s, double rho_c_inclusion) {
  const double V = std::pow(2.2e-3, 3), v = s.value("volume_fraction_elements", 0.0);
  CHECK(s["volume_m3"].get<double>() == Approx(V).epsilon(1e-9));
  CHECK(s["outer_face_area_m2"].get<double>() == Approx(6 * 2.2e-3 * 2.2e-3).epsilon(1e-9));
  CHECK(s["heat_capacity_J_per_K"].get<double>() == Approx(V * ((1 - v) * 2570 * 840 + v * rho_c_inclusion)).epsilon(1e-9));
}

}  // namespace

TEST_CASE("quench_glass, short: a 200 K water quench cracks the glass and leaves it softer and weaker", "[cli][scenario][thermal][slow]") {
  // dT = 200 K is four times the critical dT of this sample (docs/thermal.md, "Thermal shock").
  const json s = run_scenario("quench-glass", kThermalShock + "quench_glass.yaml" + kShortQuench);
  const json& shock = s["stages"][0];
  CHECK(shock["type"] == "thermal");
  REQUIRE(shock["broken_bonds"].get<long>() > 0);
  CHECK(shock["first_break_time_s"].get<double>() > 0);
  CHECK(shock["first_break_time_s"].get<double>() <= 0.1);
  CHECK(shock["T_min_K"].get<double>() >= 293.15 - 1e-9);  // nothing cools below the water
  check_thermal_totals(s, 0);
  // The frozen test breaks nothing; the intact glass has E_M 73.7 GPa, sigma_M_f 54.1 MPa at this
  // resolution (scenarios/materials/glass.yaml): the quench takes more than 10 % of both.
  const json& frozen = s["stages"][3];
  CHECK(frozen["broken_bonds"] == 0);
  CHECK(frozen["E_M_Pa"].get<double>() < 0.9 * 73.7e9);
  const json& pull = s["stages"][4];
  REQUIRE(pull["failed"] == true);
  CHECK(pull["sigma_f_M_Pa"].get<double>() < 0.9 * 54.1e6);
}

TEST_CASE("quench_two_phase, short: the quenched composite is cracked below its undamaged bounds", "[cli][scenario][thermal][slow]") {
  const json s = run_scenario("quench-two-phase", kThermalShock + "quench_two_phase.yaml" + kShortQuench);
  CHECK(s["volume_fraction"].get<double>() == Approx(0.30).margin(0.01));
  CHECK(s["stages"][0]["broken_bonds"].get<long>() > 0);
  check_thermal_totals(s, 3970 * 880);
  // Cracked glass: softer than the lower Hashin-Shtrikman bound of the intact phases (Figure 15).
  CHECK(s["E_M_Pa"].get<double>() < s["E_lower_Pa"].get<double>());
  CHECK(s["stages"][3]["broken_bonds"] == 0);
}
