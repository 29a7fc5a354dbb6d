#include "thermodem/scenario/key_builders.hpp"

#include "thermodem/core/types.hpp"
#include "thermodem/thermal/conduction.hpp"
#include "thermodem/virtual_tests/stages.hpp"

#include <iterator>

namespace dem::key_builders {

// The thermal stage's keys (virtual_tests/thermal_stage.hpp, docs/thermal.md).
std::vector<ScenarioKey> thermal_stage_keys() {
  const ThermalStage th;
  const std::string stage = "stages[].thermal", faces = stage + ".faces", face = faces + ".<face>";
  const std::string schedule = "; a number, or a list of `[t_s, value]` points (t from the stage's start, increasing "
                               "strictly), linear between them and held outside";
  std::vector<ScenarioKey> t = {
      number(stage, "duration_s", "s", gt(0), req, "", "the stage's thermal time"),
      conditional(number(stage, "time_step_s", "s", gt(0), opt, "0.9 of the explicit scheme's stable step",
                         "the thermal step (the last one shortened to land on `duration_s`)"),
                  "required with `scheme: implicit`"),
      choice(stage, "scheme", {std::begin(kThermalSchemeNames), std::end(kThermalSchemeNames)},
             kThermalSchemeNames[th.scheme],
             "`implicit`: backward Euler (unconditionally stable); `explicit`: forward Euler under its stable step"),
      number(stage, "initial_T_K", "K", gt(0), opt, "the sample's temperature (its field, if it has one)",
             "a uniform temperature the stage starts from (a quench's hot sample)"),
      number(stage, "broken_conductance_fraction", "1", in(0, false, 1, false), opt,
             text(th.broken_conductance_fraction), "what a broken bond keeps of its conductance (0: a crack insulates)"),
      choice(stage, "mechanics", {std::begin(kStageSolverNames), std::begin(kStageSolverNames) + kElasticStageSolvers},
             kStageSolverNames[static_cast<int>(th.mechanics)],
             "after each thermal step: `explicit`, `iterations_per_step` damped iterations; `static`, a static "
             "equilibrium (libdem/static) first, then the iterations (which check the failure criterion)"),
      integer(stage, "iterations_per_step", 0, kNoMax, opt, text(th.iterations_per_step),
              "explicit iterations after each thermal step"),
      base(stage, "frozen", KeyKind::flag, opt, text(th.frozen, 'b'), "no bond breaks during the stage"),
      base(stage, "held_faces", KeyKind::list, opt, "none",
           "faces held as rollers during the stage (`x_minus` ... `z_plus`: their elements' normal displacement "
           "fixed), freed at its end"),
      base(stage, "faces", KeyKind::map, opt, "all adiabatic",
           "the box faces' conditions: `all`, then `x_minus` ... `z_plus` (each overrides `all`)"),
      base(faces, "all", KeyKind::map, opt, "", "every face's condition (section `" + face + "`)")};
  for (const char* name : kFaceNames)
    t.push_back(base(faces, name, KeyKind::map, opt, "adiabatic", "this face's condition (section `" + face + "`)"));
  ScenarioKey condition = choice(face, "condition", {std::begin(kFaceConditionNames), std::end(kFaceConditionNames)},
                                "", "`adiabatic`, `temperature` (held at `T_K`), `flux` (`q_W_per_m2` in), "
                                "`convection` (h (T - T_inf): `h_W_per_m2_K`, `T_inf_K`)");
  condition.need = req;
  t.push_back(condition);
  t.push_back(conditional(number(face, "T_K", "K", gt(0), opt, "", "the held temperature" + schedule),
                          "with `condition: temperature`"));
  t.push_back(conditional(number(face, "q_W_per_m2", "W/m^2", finite(), opt, "", "the heat flux into the sample" + schedule),
                          "with `condition: flux`"));
  t.push_back(conditional(number(face, "T_inf_K", "K", gt(0), opt, "", "the surroundings' temperature" + schedule),
                          "with `condition: convection`"));
  t.push_back(conditional(number(face, "h_W_per_m2_K", "W/(m^2 K)", ge(0), opt, "",
                                 "the heat transfer coefficient" + schedule),
                          "with `condition: convection`"));
  return t;
}

}  // namespace dem::key_builders
