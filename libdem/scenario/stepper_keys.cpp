#include "thermodem/scenario/key_builders.hpp"

#include "thermodem/core/types.hpp"
#include "thermodem/stepper/stepper_state.hpp"
#include "thermodem/thermal/conduction.hpp"

#include <iterator>

namespace dem::key_builders {

// The stepper's mode (`stepper.thermal`: stepper/stepper_state.hpp's ThermalStepping,
// docs/thermal.md "The stepper in thermal mode"), for the FMU and Python's Stepper.
std::vector<ScenarioKey> stepper_mode_keys() {
  const ThermalStepping th;
  const std::string section = "stepper.thermal";
  return {
      base("stepper", "thermal", KeyKind::map, opt, "none (uniform mode: the input `T` is the sample's temperature)",
           "the thermal mode of the FMU's and Python's stepper: a temperature per element conducted through the "
           "bonds, the inputs `T_inf` [K] and `h` [W/(m^2 K)] the surroundings of the faces named, the mechanics "
           "quasi-static per thermal step as in a `thermal` stage"),
      number(section, "time_step_s", "s", gt(0), req, "", "the thermal step; the master's steps are cut on its grid"),
      choice(section, "scheme", {std::begin(kThermalSchemeNames), std::end(kThermalSchemeNames)},
             kThermalSchemeNames[th.scheme],
             "`implicit`: backward Euler (unconditionally stable); `explicit`: forward Euler, `time_step_s` under its "
             "stable step"),
      integer(section, "iterations_per_step", 0, kNoMax, opt, text(th.iterations_per_step),
              "explicit iterations after each thermal step"),
      number(section, "broken_conductance_fraction", "1", in(0, false, 1, false), opt,
             text(th.broken_conductance_fraction), "what a broken bond keeps of its conductance (0: a crack insulates)"),
      number(section, "initial_T_K", "K", gt(0), opt, "the sample's temperature",
             "a uniform temperature the field starts from"),
      base(section, "faces", KeyKind::list, opt, "all six",
           "the box faces in convection with the surroundings (`x_minus` ... `z_plus`); the others adiabatic. Each "
           "listed face may have inputs of its own over `T_inf` and `h` (the FMU's `T_inf_<face>`, `h_<face>`; "
           "Python's `set_face_surroundings`), refused on a face not listed")};
}

}  // namespace dem::key_builders
