#include "python/module_support.hpp"

#include "thermodem/core/thread_team.hpp"
#include "thermodem/stepper/stepper_outputs.hpp"

#include <pybind11/numpy.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace thermodem::python {

namespace fs = std::filesystem;

py::object to_python(const nlohmann::json& j) {
  using V = nlohmann::json::value_t;
  switch (j.type()) {
    case V::boolean: return py::bool_(j.get<bool>());
    case V::number_integer: return py::int_(j.get<std::int64_t>());
    case V::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case V::number_float: return py::float_(j.get<double>());
    case V::string: return py::str(j.get<std::string>());
    case V::array: {
      py::list list;
      for (const auto& e : j) list.append(to_python(e));
      return std::move(list);
    }
    case V::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return std::move(dict);
    }
    default: return py::none();
  }
}

py::dict to_python(const dem::Vibration& v) {
  py::dict d;
  d["kinetic_J"] = v.kinetic_J;
  d["elastic_J"] = v.elastic_J;
  d["reference_J"] = v.reference_J;
  d["ratio"] = v.ratio;
  return d;
}

py::dict break_record(const std::vector<dem::BreakEvent>& log) {
  const auto n = static_cast<py::ssize_t>(log.size());
  py::array_t<std::uint64_t> iteration(n);
  py::array_t<double> T(n), x(n), y(n), z(n), hydrostatic(n);
  py::array_t<std::uint32_t> element(n), bond(n);
  for (py::ssize_t k = 0; k < n; ++k) {
    const dem::BreakEvent& e = log[static_cast<std::size_t>(k)];
    iteration.mutable_at(k) = e.iteration;
    T.mutable_at(k) = e.temperature_K;
    element.mutable_at(k) = e.element;
    bond.mutable_at(k) = e.bond;
    x.mutable_at(k) = e.position.x();
    y.mutable_at(k) = e.position.y();
    z.mutable_at(k) = e.position.z();
    hydrostatic.mutable_at(k) = e.hydrostatic_Pa;
  }
  py::dict d;
  d["iteration"] = iteration;
  d["T_K"] = T;
  d["element"] = element;
  d["bond"] = bond;
  d["x_m"] = x;
  d["y_m"] = y;
  d["z_m"] = z;
  d["hydrostatic_stress_Pa"] = hydrostatic;
  return d;
}

bool is_hdf5_file(const fs::path& file) {
  static const char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  return in.read(head, sizeof head) && std::memcmp(head, kSignature, sizeof head) == 0;
}

dem::Boundary boundary_of(const std::string& name) {
  dem::Boundary b;
  if (!dem::boundary_from_name(name, b))
    throw std::invalid_argument("boundary must be " + dem::boundary_choices() + ", got '" + name + "'");
  return b;
}

int threads_of(const std::optional<int>& threads) {
  if (threads && (*threads < 0 || *threads > dem::kMaxThreads))
    throw std::invalid_argument("threads must be None, 0 (all the CPUs) or a count up to " +
                                std::to_string(dem::kMaxThreads) + ", got " + std::to_string(*threads));
  return threads.value_or(-1);
}

SettingValues setting_values(const py::kwargs& kwargs) {
  SettingValues values;
  for (const auto& [k, v] : kwargs) {
    const std::string name = py::str(k);
    const dem::StepperSettingSpec* spec = dem::find_stepper_setting(name);
    if (!spec) {
      std::string known;
      for (const dem::StepperSettingSpec& s : dem::stepper_setting_specs()) known += std::string(", ") + s.key;
      throw py::type_error("Stepper() got an unexpected keyword argument '" + name +
                           "' (keywords: threads, overrides, boundary, relaxation" + known + ")");
    }
    if (name != spec->key &&
        PyErr_WarnEx(PyExc_DeprecationWarning,
                     ("Stepper(" + name + "=...): the keyword is now " + spec->key + ", the name settings returns")
                         .c_str(),
                     1) < 0)
      throw py::error_already_set();
    if (v.is_none()) continue;
    // Whole: an int or a numpy integer (with __index__); a real: also a float or a numpy float
    // (with __float__). Not a bool.
    const bool is_bool = py::isinstance<py::bool_>(v);
    const bool whole = !is_bool && PyIndex_Check(v.ptr());
    const PyNumberMethods* n = Py_TYPE(v.ptr())->tp_as_number;
    const bool real = !is_bool && n && n->nb_float;
    if (spec->count && !whole)
      throw std::invalid_argument(std::string(spec->key) + " must be a whole number, got " + py::repr(v).cast<std::string>());
    if (!spec->count && !whole && !real)
      throw std::invalid_argument(std::string(spec->key) + " must be a number, got " + py::repr(v).cast<std::string>());
    const double x = py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
    if (const std::string why = dem::range_error(*spec, x); !why.empty())
      throw std::invalid_argument(std::string(spec->key) + " " + why);
    values.emplace_back(spec, x);
  }
  return values;
}

std::string stepper_settings_doc() {
  std::string d = "Stepper(path=None, *, threads=None, overrides=[], boundary='free', relaxation=None, "
                  "**settings): a scenario, checkpoint or run folder (docs/python.md). settings, by the names "
                  "settings returns:";
  for (const dem::StepperSettingSpec& s : dem::stepper_setting_specs())
    d += std::string("\n  ") + s.key + " [" + s.unit + "], " + dem::range_text(s) + ", default " +
         dem::default_text(s) + ": " + s.meaning;
  return d;
}

namespace {
PyObject* physics_warning_type = nullptr;  // the module's, alive as long as the module
}  // namespace

void add_physics_warning(py::module_& m) {
  physics_warning_type = PyErr_NewExceptionWithDoc(
      "thermodem.PhysicsWarning",
      "A physics guard's warning: a result read off a state that is not quasi-static (a vibrating or "
      "unrelaxed sample), with the key to change in its message (docs/reliability.md, \"Physics guards\").",
      PyExc_RuntimeWarning, nullptr);
  if (!physics_warning_type) throw py::error_already_set();
  m.add_object("PhysicsWarning", py::reinterpret_borrow<py::object>(physics_warning_type));
}

void physics_warning(const std::string& message) {
  if (PyErr_WarnEx(physics_warning_type, message.c_str(), 1) < 0) throw py::error_already_set();
}

void warn_of_summary(const nlohmann::json& summary) {
  const auto w = summary.find("warnings");
  if (w == summary.end() || !w->is_array()) return;
  for (const nlohmann::json& x : *w)
    physics_warning("stage " + x.value("stage", nlohmann::json(0)).dump() + " (" + x.value("stage_type", "") +
                    "): " + x.value("message", ""));
}

py::dict output_variables() {
  py::dict d;
  for (const dem::StepperOutputSpec& spec : dem::stepper_output_specs()) {
    py::dict entry;
    entry["unit"] = spec.unit;
    entry["type"] = dem::output_kind_name(spec.kind);
    entry["description"] = spec.meaning;
    d[spec.name] = entry;
  }
  return d;
}

py::dict outputs_of(const dem::StepperOutputs& o) {
  py::dict d;
  for (const dem::StepperOutputSpec& spec : dem::stepper_output_specs())
    if (spec.count)
      d[spec.name] = py::int_(spec.count(o));
    else
      d[spec.name] = py::float_(spec.real(o));
  return d;
}

}  // namespace thermodem::python
