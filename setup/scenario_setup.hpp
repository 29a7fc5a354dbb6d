// From a validated scenario to its sample (built or loaded, inclusions placed, notch cut). The
// engine over it comes from the one factory, setup/stepper_factory.hpp.
#pragma once

#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/sample_cache.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dem {

// "file" of the scenario, or its name for a scenario from a string.
std::string origin_of(const Scenario& scenario);

// Progress of a sample build: phase name and fraction done.
using BuildProgress = std::function<void(const std::string& phase, double fraction)>;

// Builds (with `progress`, may be empty) or loads the scenario's sample and its statistics,
// then places the scenario's inclusions (sample.inclusions) if any, then cuts its notch
// (sample.notch) if any; their reports go to `inclusions` and `notch` when given (`stats`
// counts the bonds left). The packing runs on `threads` threads (< 0: the scenario's
// `threads`; 0: the OpenMP default). With a `cache` of a folder, a sample.build goes through it
// (cached_build, sample_cache.hpp: the same sample, read when built before) and `cache` says what
// happened; a sample.load does not. Throws SampleFileError, or ScenarioError for inclusions
// that do not fit or a notch outside the box.
SampleGeometry make_sample(const Scenario& scenario, SampleStats& stats,
                           std::optional<InclusionReport>* inclusions = nullptr,
                           const BuildProgress& progress = {}, std::optional<NotchReport>* notch = nullptr,
                           int threads = -1, SampleCache* cache = nullptr);

}  // namespace dem
