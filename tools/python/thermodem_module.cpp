// The Python module `thermodem` (docs/python.md): a thin pybind11 layer over dem::Stepper and
// the driver's run() and bounds. The engine comes from the one factory (setup/stepper_factory.hpp)
// as the driver's and the FMU's do, outputs() takes its names, units and values from the
// stepper's output table (stepper/stepper_outputs.hpp), and the arrays are numpy views of the
// engine's own memory.
#include "python/module_support.hpp"

#include "driver/bounds_table.hpp"
#include "driver/checkpoint_files.hpp"
#include "driver/run.hpp"
#include "driver/snapshots.hpp"
#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/checkpoints/sample_file.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/setup/stepper_factory.hpp"
#include "thermodem/stepper/step_guard.hpp"
#include "thermodem/stepper/stepper.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using namespace thermodem::python;  // module_support.hpp

// HDF5 needs no lock here: every HDF5 call of the libraries takes theirs (checkpoints/
// hdf5_lock.hpp), and every call below that reads or writes a file releases the GIL first.

// Holds `m`, waiting for it without the GIL, so that a thread running the engine (GIL
// released) can finish and let go of it.
class Hold {
 public:
  explicit Hold(std::mutex& m) : lock_(m, std::defer_lock) {
    py::gil_scoped_release release;
    lock_.lock();
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// A Python Stepper: the dem::Stepper and what a checkpoint of it needs besides its state.
class Stepper {
 public:
  struct Settings {
    int threads = -1;  // threads_of()
    std::vector<std::string> overrides;
    std::string boundary = "free";
    std::optional<std::string> relaxation;
    SettingValues values;  // the numeric settings given
    bool any_stepper_setting() const { return relaxation || !values.empty(); }
  };

  // Warns (thermodem.PhysicsWarning) of what the scenario's own guards find
  // (dem::calibration_warnings).
  Stepper(const std::optional<fs::path>& path, const Settings& s) {
    std::vector<dem::GuardWarning> warnings;
    {
      py::gil_scoped_release release;
      std::error_code ec;
      if (path && (fs::is_directory(*path, ec) || is_hdf5_file(*path)))
        open_checkpoint(*path, s);
      else
        warnings = open_scenario(path ? path->string() : std::string(), s);
    }
    for (const dem::GuardWarning& w : warnings) physics_warning(w.message);
  }

  void set_temperature(double kelvin) {
    Hold busy(mutex_);
    live().set_temperature(kelvin);
  }
  void set_surroundings(double T_inf_K, double h_W_per_m2_K) {
    Hold busy(mutex_);
    live().set_surroundings(T_inf_K, h_W_per_m2_K);
  }
  // Face `face`'s own surroundings (dem::FaceInputs): None follows the all-faces input.
  void set_face_surroundings(const std::string& face, std::optional<double> T_inf_K, std::optional<double> h) {
    Hold busy(mutex_);
    const auto* it = std::find(std::begin(dem::kFaceNames), std::end(dem::kFaceNames), face);
    if (it == std::end(dem::kFaceNames))
      throw std::invalid_argument("set_face_surroundings: no face '" + face + "' (x_minus, x_plus, y_minus, y_plus, "
                                  "z_minus or z_plus)");
    live().set_face_surroundings(static_cast<dem::Face>(it - std::begin(dem::kFaceNames)),
                                 T_inf_K.value_or(dem::kFollowT_inf_K), h.value_or(dem::kFollowH));
  }
  // Refused on free faces (they take no strain: the input would be ignored).
  void set_imposed_strain(double xx, double yy, double zz) {
    Hold busy(mutex_);
    if (live().state().settings.boundary != dem::Boundary::imposed_strain)
      throw std::invalid_argument("set_imposed_strain: this stepper's boundary is '" +
                                  std::string(dem::boundary_name(live().state().settings.boundary)) +
                                  "' (traction-free faces take no imposed strain); open it with "
                                  "boundary='imposed_strain'");
    const double eps[3] = {xx, yy, zz};
    live().set_imposed_strain(eps);
  }
  // Advances, then warns (thermodem.PhysicsWarning) of what the step guard found
  // (stepper/step_guard.hpp), each quantity once.
  void advance(double master_dt_s) {
    Hold busy(mutex_);
    dem::Stepper& s = live();
    std::vector<dem::GuardWarning> found;
    {
      py::gil_scoped_release release;
      s.advance(master_dt_s);
      found = guard_->after_advance(s);
    }
    for (const dem::GuardWarning& w : found) physics_warning(w.message);
  }
  // The vibration against the elastic energy now (probes/vibration.hpp: one pass).
  py::dict vibration() {
    Hold busy(mutex_);
    py::dict d = to_python(dem::vibration(engine()));
    d["ring_down_iterations"] = guard_->ring_down_iterations();
    return d;
  }

  // Lets go of the engine (its memory stays while a view of it lives); every later call but
  // close() raises ValueError, as a closed file's do.
  void close() {
    Hold busy(mutex_);
    stepper_.reset();
  }
  bool closed() {
    Hold busy(mutex_);
    return !stepper_;
  }

  // The stepper's outputs by name (libdem/stepper/stepper_outputs.hpp: the FMU's output variables).
  py::dict outputs() {
    Hold busy(mutex_);
    return outputs_of(live().outputs());
  }

  // Read-only numpy views of the engine's arrays; each keeps the engine it views alive.
  py::tuple positions() {
    Hold busy(mutex_);
    const dem::Vec3Array& x = engine().elements().position;
    return py::make_tuple(view(x.x), view(x.y), view(x.z));
  }
  py::array phases() {
    Hold busy(mutex_);
    return view(engine().elements().phase);
  }
  py::array radii() {
    Hold busy(mutex_);
    return view(engine().elements().radius);
  }
  py::array broken() {
    Hold busy(mutex_);
    return view(engine().bonds().broken);
  }
  py::tuple bond_ends() {
    Hold busy(mutex_);
    return py::make_tuple(view(engine().bonds().i), view(engine().bonds().j));
  }

  // The break record (copies: it grows): iteration, temperature [K], element, bond, position [m].
  py::dict breaks() {
    Hold busy(mutex_);
    return break_record(engine().break_log());
  }

  void save(const fs::path& file) {
    Hold busy(mutex_);
    py::gil_scoped_release release;
    dem::write_checkpoint(checkpoint(), file);
  }

  // Replaces the state by a checkpoint's (a file, or a run folder's newest complete one).
  void restore(const fs::path& path) {
    Hold busy(mutex_);
    py::gil_scoped_release release;
    thermodem::FoundCheckpoint found = thermodem::find_checkpoint(path);
    replace(std::move(found.checkpoint));
  }

  // The full state as bytes (the FMU state's checkpoint encoding) and back.
  py::bytes state_bytes() {
    Hold busy(mutex_);
    std::vector<std::byte> b;
    {
      py::gil_scoped_release release;
      b = dem::serialize_checkpoint(checkpoint());
    }
    return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
  }
  void restore_bytes(const py::bytes& bytes) {
    Hold busy(mutex_);
    const std::string_view b(bytes);  // `bytes` is held by the caller
    py::gil_scoped_release release;
    replace(dem::deserialize_checkpoint(reinterpret_cast<const std::byte*>(b.data()), b.size()));
  }

  void export_vtu(const fs::path& file) {
    Hold busy(mutex_);
    py::gil_scoped_release release;
    thermodem::write_vtu(engine(), file);
  }

  // Scalars of the state (read under the lock: another thread may be advancing).
  template <class F>
  auto read(F f) {
    Hold busy(mutex_);
    return f(live());
  }
  // Every setting of the table by its key, then relaxation and boundary.
  py::dict settings() {
    Hold busy(mutex_);
    const dem::StepperSettings& s = live().state().settings;
    py::dict d;
    for (const dem::StepperSettingSpec& spec : dem::stepper_setting_specs())
      if (spec.count)
        d[spec.key] = s.*spec.count;
      else
        d[spec.key] = s.*spec.real;
    d["relaxation"] = dem::relaxation_name(s.relaxation);
    d["boundary"] = dem::boundary_name(s.boundary);
    return d;
  }
  std::string scenario_name() {
    Hold busy(mutex_);
    return scenario_.name;
  }
  std::string scenario_text() {
    Hold busy(mutex_);
    return scenario_.text;
  }

 private:
  // The stepper, or ValueError once closed.
  dem::Stepper& live() const {
    if (!stepper_) throw py::value_error("the Stepper is closed");
    return *stepper_;
  }
  const dem::Engine& engine() const { return live().engine(); }

  // Returns the scenario's own warnings (ScenarioStepper::warnings).
  std::vector<dem::GuardWarning> open_scenario(const std::string& file, const Settings& s) {
    const dem::Scenario sc = thermodem::scenario_to_run(file, s.overrides);
    // The settings of the scenario's first schedule stage, as `thermodem run` steps it.
    dem::StepperSettings settings = dem::schedule_settings(sc);
    for (const auto& [spec, value] : s.values) dem::assign(settings, *spec, value);
    if (s.relaxation && !dem::relaxation_from_name(*s.relaxation, settings.relaxation))
      throw std::invalid_argument("relaxation must be " + dem::relaxation_choices() + ", got '" + *s.relaxation + "'");
    settings.boundary = boundary_of(s.boundary);
    dem::ScenarioStepper opened = dem::stepper_from_scenario(sc, settings, s.threads);
    std::vector<dem::GuardWarning> warnings = std::move(opened.warnings);
    take(std::move(opened));
    return warnings;
  }

  void open_checkpoint(const fs::path& path, const Settings& s) {
    if (!s.overrides.empty() || s.boundary != "free" || s.any_stepper_setting())
      throw std::invalid_argument(path.string() +
                                  ": a checkpoint carries its own scenario and stepper settings; only threads= "
                                  "can be given with it");
    thermodem::FoundCheckpoint found = thermodem::find_checkpoint(path);
    take(dem::stepper_from_checkpoint(std::move(found.checkpoint), std::max(s.threads, 0), found.file.parent_path()));
  }

  void take(dem::ScenarioStepper opened) {
    stepper_ = std::make_shared<dem::Stepper>(std::move(opened.stepper));
    scenario_ = std::move(opened.scenario);
    stage_index_ = opened.stage_index;
    guard_.emplace(engine(), opened.guards, [](const dem::StepperSettingSpec& spec) { return std::string(spec.key); },
                   "rate_control in the scenario's schedule stage");
  }

  dem::Checkpoint checkpoint() const { return dem::checkpoint_of(live(), scenario_, stage_index_); }

  // Takes a checkpoint's state. Views handed out so far must not dangle: with the same element
  // and bond counts the state is copied into the engine's arrays where they are (a vector's copy
  // assignment keeps its storage when the size fits), so the views show the restored state;
  // otherwise the stepper is a new one and old views keep the old engine alive.
  void replace(dem::Checkpoint c) {
    dem::ScenarioStepper fresh = dem::stepper_from_checkpoint(std::move(c), 0, scenario_.directory);
    fresh.stepper.engine().set_threads(engine().requested_threads());
    scenario_ = std::move(fresh.scenario);
    stage_index_ = fresh.stage_index;
    const dem::Engine& e = fresh.stepper.engine();
    if (e.elements().size() != engine().elements().size() || e.bonds().size() != engine().bonds().size()) {
      stepper_ = std::make_shared<dem::Stepper>(std::move(fresh.stepper));
      guard_->restart(engine(), fresh.guards);
      return;
    }
    dem::Engine kept = std::move(stepper_->engine());  // moves keep the storage
    try {
      kept = fresh.stepper.engine();
    } catch (...) {
      stepper_->engine() = std::move(kept);  // as it was
      throw;
    }
    *stepper_ = dem::Stepper(std::move(kept), fresh.stepper.state());
    guard_->restart(engine(), fresh.guards);
  }

  template <class T>
  py::array view(const std::vector<T>& v) const {
    auto* owner = new std::shared_ptr<dem::Stepper>(stepper_);
    py::capsule base(owner, [](void* p) { delete static_cast<std::shared_ptr<dem::Stepper>*>(p); });
    py::array_t<T> a({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))}, v.data(), base);
    a.attr("setflags")(py::arg("write") = false);
    return std::move(a);
  }

  std::shared_ptr<dem::Stepper> stepper_;
  dem::ScenarioRecord scenario_;    // what its checkpoints carry besides the state
  std::uint64_t stage_index_ = 0;   // the stage of the checkpoint it was opened from (or restored)
  std::optional<dem::StepGuard> guard_;  // after every advance (quantities warned once per Stepper)
  std::mutex mutex_;                // one call on the engine at a time
};

py::dict run(const std::optional<fs::path>& scenario, const std::optional<fs::path>& out,
             const std::optional<int>& threads, const std::vector<std::string>& overrides, bool quiet,
             std::uint64_t checkpoint_every, double checkpoint_seconds, std::size_t keep,
             const std::vector<double>& checkpoint_at, bool force) {
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    const dem::Scenario sc = thermodem::scenario_to_run(scenario ? scenario->string() : std::string(), overrides);
    thermodem::RunOptions opt;
    opt.out_dir = out ? *out : thermodem::default_out_dir(sc);
    opt.threads = threads_of(threads);
    opt.quiet = quiet;
    opt.force = force;
    opt.names = thermodem::kPythonFolderNames;
    opt.progress.enabled = !quiet;  // as `thermodem run --quiet`
    opt.checkpoints.every_iterations = checkpoint_every;
    opt.checkpoints.every_seconds = checkpoint_seconds;
    opt.checkpoints.keep = keep;
    opt.checkpoints.at_master_times_s = checkpoint_at;
    summary = thermodem::run_scenario(sc, opt);
  }
  warn_of_summary(summary);
  return to_python(summary);
}

py::object bounds(const std::optional<double>& fraction, double matrix_E, double matrix_nu, double matrix_alpha,
                  double inclusion_E, double inclusion_nu, double inclusion_alpha, double delta_T) {
  const dem::IsotropicPhase matrix{matrix_E, matrix_nu, matrix_alpha};
  const dem::IsotropicPhase inclusion{inclusion_E, inclusion_nu, inclusion_alpha};
  thermodem::check_bounds_inputs(matrix, inclusion, delta_T, thermodem::Spelling::python);
  if (fraction)
    return to_python(thermodem::bounds_row(matrix, inclusion, *fraction, delta_T));
  py::list rows;
  for (int i = 0; i < thermodem::kBoundsTableRows; ++i)
    rows.append(to_python(thermodem::bounds_row(matrix, inclusion, thermodem::kBoundsTableStep * i, delta_T)));
  return std::move(rows);
}

struct InputErrorTag {};

// thermodem.Stepper: its constructor, methods and read-only properties.
void bind_stepper(py::module_& m) {
  using S = Stepper;
  py::class_<S>(m, "Stepper",
                "A sample and its co-simulation stepper (DESIGN §2), opened on a scenario, a checkpoint or a run "
                "folder; the same engine as `thermodem run` and the FMU build.")
      .def(py::init([](const std::optional<fs::path>& path, std::optional<int> threads,
                       std::vector<std::string> overrides, std::string boundary,
                       std::optional<std::string> relaxation, const py::kwargs& settings) {
             S::Settings s;
             s.threads = threads_of(threads);
             s.overrides = std::move(overrides);
             s.boundary = std::move(boundary);
             s.relaxation = std::move(relaxation);
             s.values = setting_values(settings);
             return std::make_unique<S>(path, s);
           }),
           py::arg("path") = py::none(), py::kw_only(), py::arg("threads") = py::none(),
           py::arg("overrides") = std::vector<std::string>{}, py::arg("boundary") = "free",
           py::arg("relaxation") = py::none(), stepper_settings_doc().c_str())
      .def("set_temperature", &S::set_temperature, py::arg("kelvin"), "input temperature [K] for the next advance")
      .def("set_surroundings", &S::set_surroundings, py::arg("T_inf"), py::arg("h"),
           "thermal mode (the scenario's stepper.thermal): the surroundings' temperature T_inf [K] > 0 and the heat "
           "transfer coefficient h [W/(m2 K)] >= 0 of the faces in convection, for the next advance")
      .def("set_face_surroundings", &S::set_face_surroundings, py::arg("face"), py::arg("T_inf") = py::none(),
           py::arg("h") = py::none(),
           "thermal mode: face's ('x_minus' ... 'z_plus') own surroundings over set_surroundings' for the next "
           "advances, T_inf [K] > 0 and h [W/(m2 K)] >= 0; None (or T_inf 0, h -1): the face follows "
           "set_surroundings'. InputError for a face the scenario's stepper.thermal.faces does not list")
      .def("set_imposed_strain", &S::set_imposed_strain, py::arg("eps_xx"), py::arg("eps_yy"), py::arg("eps_zz"),
           "imposed macroscopic strains [1], |eps| < 0.1; only with boundary='imposed_strain' (else InputError)")
      .def("close", &S::close, "let go of the engine; later calls raise ValueError")
      .def_property_readonly("closed", &S::closed, "True after close()")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](S& s, const py::args&) { s.close(); })
      .def("advance", &S::advance, py::arg("h"),
           "advance master time by h >= 0 [s]: ramp to the input temperature, relax (GIL released)")
      .def("vibration", &S::vibration,
           "the kinetic energy beyond a homogeneous motion against the elastic energy now [J] (ratio: the "
           "measure of guards.kinetic_strain_ratio; ring_down_iterations: the step guard's)")
      .def("outputs", &S::outputs, "the FMU's outputs by name (units: thermodem.output_variables())")
      .def_property_readonly("positions", &S::positions, "(x, y, z) element centres [m], read-only views")
      .def_property_readonly("phases", &S::phases, "element phase (0 matrix, 1 inclusion), read-only view")
      .def_property_readonly("radii", &S::radii, "element radius [m], read-only view")
      .def_property_readonly("broken", &S::broken, "per bond 1 once broken, read-only view")
      .def_property_readonly("bond_ends", &S::bond_ends, "(i, j) element indices of each bond, read-only views")
      .def("breaks", &S::breaks, "the break record: a dict of arrays (copies)")
      .def("save", &S::save, py::arg("file"), "write a checkpoint (HDF5, checkpoints/FORMAT.md)")
      .def("restore", &S::restore, py::arg("path"), "take a checkpoint's state (a file or a run folder)")
      .def("state_bytes", &S::state_bytes, "the full state as bytes")
      .def("restore_bytes", &S::restore_bytes, py::arg("state"), "take the state of state_bytes()")
      .def("export_vtu", &S::export_vtu, py::arg("file"), "write the state as a ParaView snapshot (.vtu)")
      .def_property_readonly(
          "temperature", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().temperature(); }); },
          "the sample's temperature [K]")
      .def_property_readonly(
          "input_temperature",
          [](S& s) { return s.read([](const dem::Stepper& t) { return t.state().input_T_K; }); },
          "the input temperature [K] of the next advance")
      .def_property_readonly(
          "master_time", [](S& s) { return s.read([](const dem::Stepper& t) { return t.state().master_time_s; }); },
          "master time advanced so far [s]")
      .def_property_readonly(
          "iteration", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().iteration(); }); },
          "DEM iterations since the sample was built")
      .def_property_readonly(
          "time_step", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().time_step(); }); },
          "DEM time step [s]")
      .def_property_readonly(
          "elements", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().elements().size(); }); },
          "number of elements")
      .def_property_readonly(
          "bonds", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().bonds().size(); }); },
          "number of bonds")
      .def_property_readonly(
          "broken_bonds", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().broken_bonds(); }); },
          "number of broken bonds")
      .def_property_readonly(
          "threads", [](S& s) { return s.read([](const dem::Stepper& t) { return t.engine().threads(); }); },
          "OpenMP threads of the engine")
      .def_property_readonly("scenario_name", &S::scenario_name)
      .def_property_readonly("scenario_text", &S::scenario_text, "the scenario YAML")
      .def_property_readonly("settings", &S::settings, "the stepper settings (units in the keys)");
}

}  // namespace

PYBIND11_MODULE(thermodem, m) {
  m.doc() = "thermodem: discrete-element thermo-mechanical damage of two-phase brittle materials "
            "(docs/python.md). SI units everywhere.";
  m.attr("__version__") = THERMODEM_VERSION;

  static py::exception<InputErrorTag> input_error(m, "InputError", PyExc_ValueError);
  // Every bad input is an InputError (the driver's exit code 2), the engine's and the driver's
  // std::invalid_argument too; the three below are its subclasses.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });
  py::register_exception<dem::ScenarioError>(m, "ScenarioError", input_error.ptr());
  py::register_exception<dem::CheckpointError>(m, "CheckpointError", input_error.ptr());
  py::register_exception<dem::SampleFileError>(m, "SampleFileError", input_error.ptr());
  add_physics_warning(m);

  bind_stepper(m);

  m.def("run", &run, py::arg("scenario") = py::none(), py::arg("out") = py::none(), py::kw_only(),
        py::arg("threads") = py::none(), py::arg("overrides") = std::vector<std::string>{}, py::arg("quiet") = true,
        py::arg("checkpoint_every") = 0, py::arg("checkpoint_seconds") = 0.0, py::arg("keep") = 3,
        py::arg("checkpoint_at") = std::vector<double>{}, py::arg("force") = false,
        "thermodem run: every stage of a scenario (None: the bundled default); returns summary.json as a dict");
  const dem::IsotropicPhase glass = dem::table1_glass(), alumina = dem::table1_alumina();
  m.def("bounds", &bounds, py::arg("fraction") = py::none(), py::kw_only(), py::arg("matrix_E") = glass.E_Pa,
        py::arg("matrix_nu") = glass.nu, py::arg("matrix_alpha") = glass.alpha_per_K,
        py::arg("inclusion_E") = alumina.E_Pa, py::arg("inclusion_nu") = alumina.nu,
        py::arg("inclusion_alpha") = alumina.alpha_per_K, py::arg("delta_T") = thermodem::kBoundsDefaultDeltaT_K,
        "thermodem bounds --json: a dict for one fraction, else the list over 0, 0.05, ..., 0.45");
  m.def("output_variables", &output_variables, "the FMU's output variables: unit, type, value reference, description");
}
