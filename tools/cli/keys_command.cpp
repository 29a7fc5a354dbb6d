// `thermodem keys`: every key the scenario reader accepts, with its type, unit, default and
// meaning, as the markdown of docs/scenarios.md (generated from the reader's own key table,
// libdem/scenario/scenario_keys.cpp).
#include "cli/commands.hpp"

#include "thermodem/scenario/scenario_keys.hpp"

#include <iostream>

namespace thermodem {

void add_keys_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "keys", "print every scenario key (type, unit, default, meaning) as markdown: docs/scenarios.md");
  cmd->callback([&exit_code] {
    exit_code = guarded([] { std::cout << dem::scenario_keys_markdown() << std::flush; });
  });
}

}  // namespace thermodem
