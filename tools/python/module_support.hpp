// What the Python module's bindings (thermodem_module.cpp) take their arguments through: JSON
// to Python, the kind of a path, the boundary's and threads' checks, the stepper settings given
// as keywords, read by the one settings table (libdem/stepper/stepper_settings.hpp), and the
// table of the FMU's outputs.
#pragma once

#include "thermodem/stepper/stepper_settings.hpp"
#include "thermodem/stepper/stepper_state.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace thermodem::python {

namespace py = pybind11;

// summary.json and the bounds' records as Python objects.
py::object to_python(const nlohmann::json& j);
// True when `file` starts with the HDF5 signature (a checkpoint, for Stepper(path)).
bool is_hdf5_file(const std::filesystem::path& file);
// The boundary of a name; std::invalid_argument (InputError) naming the choices otherwise.
dem::Boundary boundary_of(const std::string& name);
// threads= as `--threads`: None (the scenario's or the checkpoint's), else 0 (all the CPUs) to
// kMaxThreads; -1 for None. std::invalid_argument (InputError) naming the range otherwise.
int threads_of(const std::optional<int>& threads);

// The stepper settings given as keywords: each keyword is a setting's scenario key
// (`max_dT_per_iteration_K`), the name Stepper.settings returns; its FMU name
// (`max_dT_per_iteration`) is still taken, with a DeprecationWarning. An unknown keyword is a
// TypeError; a value of the wrong kind or out of range std::invalid_argument (InputError).
using SettingValues = std::vector<std::pair<const dem::StepperSettingSpec*, double>>;
SettingValues setting_values(const py::kwargs& kwargs);
// thermodem.output_variables(): the FMU's output variables (unit, type, value reference, description).
py::dict output_variables();
// The Stepper constructor's docstring: its keywords, the numeric settings from the table.
std::string stepper_settings_doc();

}  // namespace thermodem::python
