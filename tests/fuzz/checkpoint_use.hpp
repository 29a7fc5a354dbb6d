// What `thermodem resume` and the FMU's SetFMUstate do first with a checkpoint they have
// read: rebuild the engine (at the stored thread count) and the stepper, read the outputs
// and take one iteration. A checkpoint the reader accepts must survive this; the engine's
// own refusal (std::invalid_argument naming the state's fault) is a clean error too.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <stdexcept>

namespace thermodem::fuzz {

inline void use_checkpoint(const dem::Checkpoint& c) {
  try {
    dem::Stepper s(dem::Engine(c.engine), c.stepper);
    (void)s.outputs();
    s.engine().iterate(1);
    (void)s.outputs();
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace thermodem::fuzz
