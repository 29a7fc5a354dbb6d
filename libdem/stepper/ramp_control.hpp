// A controlled ramp's elastic energy on an engine (core/temperature_ramp.hpp's RampControl):
// the one rule for when the dilatometry and the Stepper evaluate U for it.
#pragma once

#include "thermodem/core/temperature_ramp.hpp"
#include "thermodem/engine/engine.hpp"

namespace dem {

// U into `elastic_J`, evaluated anew when it is < 0 (not yet) or the engine's iteration is a
// multiple of kRampEnergyEvery, so the evaluations fall on the same iterations however a run
// is cut and resumed.
inline double refreshed_elastic_energy(const Engine& engine, double& elastic_J) {
  if (elastic_J < 0 || engine.iteration() % kRampEnergyEvery == 0) elastic_J = engine.elastic_energy();
  return elastic_J;
}

}  // namespace dem
