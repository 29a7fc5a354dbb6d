// guarded(): the commands' exception-to-exit-code mapping (commands.hpp).
#include "cli/commands.hpp"

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <iostream>

namespace thermodem {

int guarded(const std::function<void()>& body) {
  try {
    body();
    return kExitOk;
  } catch (const dem::ScenarioError& e) {
    std::cerr << "thermodem: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const dem::CheckpointError& e) {
    std::cerr << "thermodem: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const dem::SampleFileError& e) {
    std::cerr << "thermodem: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "thermodem: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "thermodem: run failed: " << e.what() << "\n";
    return kExitFailed;
  }
}

}  // namespace thermodem
