// The stepper's output table (stepper/stepper_outputs.hpp), which the FMU's output variables
// and Python's outputs() are generated from: each row reads its own field, once. (That the
// FMU's modelDescription.xml declares exactly these rows: tests/fmi/test_fmi_state.cpp.)
#include "thermodem/stepper/stepper_outputs.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>

using namespace dem;

TEST_CASE("the stepper's output table reads each output from its own field", "[stepper]") {
  // Distinct values in every field, so that a row reading the wrong one cannot pass.
  StepperOutputs o;
  o.sigma_Pa[0] = 1.5e6;
  o.sigma_Pa[1] = -2.5e6;
  o.sigma_Pa[2] = 3.5e6;
  o.eps[0] = 1e-4;
  o.eps[1] = -2e-4;
  o.eps[2] = 3e-4;
  o.broken_bonds = 7;
  o.bonds = 28;
  o.crack_area_density_per_m = 123.25;
  o.dissipated_crack_area_density_per_m = 456.5;
  o.T_K = 573.15;
  o.iteration = 4242;
  o.softening_bonds = 5;
  o.cracking_kinetic_ratio = 2.5e-3;
  o.T_min_K = 560.5;
  o.T_max_K = 580.25;
  o.T_face_K = 565.75;
  o.master_time_s = 99;  // not an output: the FMU's time
  const std::map<std::string, double> expected = {
      {"sigma_xx", 1.5e6}, {"sigma_yy", -2.5e6}, {"sigma_zz", 3.5e6}, {"eps_xx", 1e-4}, {"eps_yy", -2e-4},
      {"eps_zz", 3e-4}, {"broken_bonds", 7}, {"bonds", 28}, {"damage", 0.25}, {"crack_area_density", 123.25},
      {"T_sample", 573.15}, {"iterations", 4242}, {"softening_bonds", 5},
      {"cracking_kinetic_ratio", 2.5e-3}, {"T_mean", 573.15}, {"T_min", 560.5}, {"T_max", 580.25},
      {"T_face_mean", 565.75}, {"dissipated_crack_area_density", 456.5}};
  std::set<std::string> names;
  for (const StepperOutputSpec& spec : stepper_output_specs()) {
    INFO(spec.name);
    CHECK(names.insert(spec.name).second);  // each name once
    REQUIRE(expected.count(spec.name) == 1);
    // Exactly one reader, the kind's; counts are discrete, without a unit.
    CHECK((spec.real == nullptr) != (spec.count == nullptr));
    CHECK((spec.kind == OutputKind::count) == (spec.count != nullptr));
    if (spec.count) {
      CHECK(spec.discrete);
      CHECK(std::string(spec.unit).empty());
      CHECK(static_cast<double>(spec.count(o)) == expected.at(spec.name));
    } else {
      CHECK(spec.real(o) == expected.at(spec.name));  // damage 7 / 28 = 0.25 exactly
    }
    CHECK(find_stepper_output(spec.name) == &spec);
  }
  CHECK(names.size() == expected.size());
  CHECK(find_stepper_output("master_time") == nullptr);
  StepperOutputs none;  // no bonds: damage 0, not 0/0
  CHECK(find_stepper_output("damage")->real(none) == 0.0);
}
