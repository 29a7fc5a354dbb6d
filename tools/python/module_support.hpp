// What the Python module's bindings (thermodem_module.cpp) take their arguments through: JSON
// to Python, the kind of a path, the boundary's and threads' checks, the stepper settings given
// as keywords, read by the one settings table (libdem/stepper/stepper_settings.hpp), and the
// stepper's outputs by their table (libdem/stepper/stepper_outputs.hpp).
#pragma once

#include "thermodem/failure/failure.hpp"
#include "thermodem/probes/guards.hpp"
#include "thermodem/probes/vibration.hpp"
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
// Stepper.vibration(): the measure's fields by name.
py::dict to_python(const dem::Vibration& v);
// Stepper.breaks(): the break record as a dict of arrays (copies).
py::dict break_record(const std::vector<dem::BreakEvent>& log);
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
// thermodem.PhysicsWarning, a RuntimeWarning: what the physics guards found (docs/python.md).
// add_physics_warning() creates it in the module; physics_warning() is warnings.warn(message,
// PhysicsWarning) (py::error_already_set when a filter makes it an error). Needs the GIL.
void add_physics_warning(py::module_& m);
void physics_warning(const std::string& message);
// Warns of every entry of summary.json's `warnings` (run()): "stage K (TYPE): MESSAGE".
void warn_of_summary(const nlohmann::json& summary);
// thermodem.output_variables(): the stepper's outputs (unit, type, description), as the FMU
// declares them (libdem/stepper/stepper_outputs.hpp).
py::dict output_variables();
// Stepper.outputs(): every output of that table by name.
py::dict outputs_of(const dem::StepperOutputs& o);
// The Stepper constructor's docstring: its keywords, the numeric settings from the table.
std::string stepper_settings_doc();

}  // namespace thermodem::python
