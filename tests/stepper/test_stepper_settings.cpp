// The stepper's settings described once (stepper/stepper_settings.hpp): the stepper, the
// scenario reader's key table and reader take their defaults and ranges from the one table.
// (The FMU's modelDescription.xml and set functions: tests/fmi/test_fmi_state.cpp.)
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/scenario/scenario_keys.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using Catch::Matchers::Contains;
using namespace dem;

namespace {

// The value just outside a setting's lower bound (a count's next whole number below).
double just_below(const StepperSettingSpec& spec) {
  if (spec.count) return spec.lower - 1;
  return spec.lower_open ? spec.lower : std::nextafter(spec.lower, -HUGE_VAL);
}
// A value outside the range that the setting's field can hold (a count holds no negative).
double outside(const StepperSettingSpec& spec) { return spec.count ? spec.upper + 1 : just_below(spec); }

// A one-stage scenario whose schedule stage sets `key: value`.
std::string schedule_scenario(const std::string& key, const std::string& value) {
  return "name: s\nsample: {build: {elements: 8, box_side_m: 1e-3, radius_range: 0, solid_fraction: 0.5}}\n"
         "materials: {matrix: {E_mu_Pa: 1e9, R_mu: 2, alpha_mu_per_K: 0, density_kg_per_m3: 1000}}\n"
         "stages:\n  - schedule: {points: [[0, 300], [10, 290]], " + key + ": " + value + "}\n";
}

}  // namespace

TEST_CASE("stepper settings: each default lies in its range, and each bound is where the stepper refuses",
          "[stepper][settings]") {
  const StepperSettings defaults;
  CHECK_NOTHROW(validate(defaults));
  for (const StepperSettingSpec& spec : stepper_setting_specs()) {
    INFO(spec.key);
    CHECK(find_stepper_setting(spec.key) == &spec);
    CHECK(find_stepper_setting(spec.fmu_name) == &spec);
    CHECK(range_error(spec, value_of(defaults, spec)).empty());
    CHECK(std::stod(default_text(spec)) == value_of(defaults, spec));
    CHECK_THAT(range_error(spec, just_below(spec)), Contains("must be " + range_text(spec)));
    CHECK_THAT(range_error(spec, std::numeric_limits<double>::infinity()), Contains("must be finite"));
    CHECK_THAT(range_error(spec, std::nan("")), Contains("must be finite"));
    if (spec.count) {
      CHECK_THAT(range_error(spec, 2.5), Contains("whole number"));
      CHECK(range_error(spec, spec.upper).empty());
      CHECK(!range_error(spec, spec.upper + 1).empty());
    }
    StepperSettings bad = defaults;
    assign(bad, spec, outside(spec));
    CHECK_THROWS_WITH(validate(bad), Contains(std::string("stepper: ") + spec.key) && Contains(range_text(spec)));
  }
  CHECK(find_stepper_setting("relaxation") == nullptr);  // a choice, not a number
}

TEST_CASE("stepper settings: the scenario's schedule keys take the table's defaults and ranges",
          "[stepper][settings][scenario]") {
  for (const StepperSettingSpec& spec : stepper_setting_specs()) {
    INFO(spec.key);
    const ScenarioKey& k = scenario_key("stages[].schedule", spec.key);
    CHECK(k.default_text == default_text(spec));
    CHECK(k.meaning == spec.meaning);
    // Just inside the range reads; just outside is refused naming the key.
    const double inside = least_allowed(spec);
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", inside);
    const Scenario s = parse_scenario(schedule_scenario(spec.key, text), "settings.yaml", ".");
    CHECK(value_of(std::get<ScheduleStage>(s.stages[0]).stepper, spec) == inside);
    std::snprintf(text, sizeof text, "%.17g", just_below(spec));
    CHECK_THROWS_WITH(parse_scenario(schedule_scenario(spec.key, text), "settings.yaml", "."),
                      Contains("settings.yaml") && Contains(spec.key));
  }
}
