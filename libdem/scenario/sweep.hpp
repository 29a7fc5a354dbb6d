// A study as one file (`thermodem sweep`, DESIGN §6): a base scenario, fixed overrides and
// the keys to vary, whose Cartesian product gives the runs; keys in the `--set` syntax
// (overrides.hpp). Every run's scenario is built and validated when the file is read, before
// any run starts.
//
//   scenario: ../validation/undamaged_vf30.yaml      # relative to the sweep file
//   set: {sample.build.elements: 10000}
//   vary:
//     sample.inclusions.volume_fraction: [0.0, 0.15, 0.30]
//     seed: [1, 2, 3, 4]
#pragma once

#include "thermodem/scenario/scenario.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace dem {

struct SweepRun {
  std::size_t index = 0;            // in the sweep's order: the first vary key slowest, the last fastest
  std::string id;                   // its folder name, "volume_fraction=0.30_seed=2" ("base" when nothing varies)
  std::vector<std::string> values;  // the YAML text of its value of each vary key, in their order ("": ~)
  std::vector<std::string> assignments;  // KEY=VALUE: the set overrides, then its vary values
  std::string scenario_text;        // the base scenario with them applied; relative paths as in the base
};

struct Sweep {
  std::filesystem::path file;           // the sweep file
  std::filesystem::path scenario_file;  // the base scenario, resolved against the sweep file's folder
  std::vector<std::pair<std::string, std::string>> set;  // key, YAML text of the value
  std::vector<std::string> vary_keys;
  // Per vary key, the YAML text of each value; "" for ~ (null), which leaves the key as the
  // base scenario has it (its run id says `key=base`).
  std::vector<std::vector<std::string>> vary_values;
  // The vary keys the runs are grouped by in table.csv: all but the replicate keys, those whose
  // last part is `seed` (`seed`, `sample.build.seed`, `sample.inclusions.seed`).
  std::vector<std::size_t> group_keys;
  std::vector<SweepRun> runs;
};

// True for a replicate key (its last dotted part is `seed`).
bool is_replicate_key(const std::string& key);

// Reads a sweep file and builds and validates the scenario of every run. Throws ScenarioError
// naming the sweep file, the key and what was expected: unknown keys, a missing or unreadable
// base scenario, an empty or non-list `vary` entry, a repeated value, a key both set and
// varied, and any override the base scenario does not take (an unknown key, a bad value),
// found by applying it to the base scenario and validating the result. `extra_set` (KEY=VALUE,
// the command line's --set) comes after the file's `set:` and wins where both set a key; on a
// varied key it narrows the list to its one value (a reduced study: --set seed=1).
Sweep read_sweep(const std::filesystem::path& file, const std::vector<std::string>& extra_set = {});

}  // namespace dem
