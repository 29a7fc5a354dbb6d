#include "python/module_support.hpp"

#include "cli/run.hpp"
#include "fmu/variables.hpp"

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
  if (threads && (*threads < 0 || *threads > thermodem::kMaxThreads))
    throw std::invalid_argument("threads must be None, 0 (all the CPUs) or a count up to " +
                                std::to_string(thermodem::kMaxThreads) + ", got " + std::to_string(*threads));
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

py::dict output_variables() {
  py::dict d;
  for (const auto& v : thermodem::fmu::variables()) {
    if (v.causality != thermodem::fmu::Causality::output) continue;
    py::dict entry;
    entry["unit"] = v.unit;
    entry["type"] = v.type == thermodem::fmu::Type::integer ? "Integer" : "Real";
    entry["value_reference"] = v.vr;
    entry["description"] = v.description;
    d[v.name] = entry;
  }
  return d;
}

}  // namespace thermodem::python
