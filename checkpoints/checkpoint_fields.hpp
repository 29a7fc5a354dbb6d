// The one field list of the checkpoint model (DESIGN §4). The HDF5 writer and reader and the
// Boost archive (both directions) all walk `visit`, so a field cannot be written and then
// forgotten on reading. Layout and names: checkpoints/FORMAT.md, section "Checkpoint".
//
// A visitor V provides, for C = Checkpoint (reading) or const Checkpoint (writing):
//   static constexpr bool reading;
//   group(name)                          following fields belong to /name
//   root_string(name, string)            a string attribute of the root
//   scalar(name, T, unit)                T: double, uint8, int32, uint64
//   array(name, double*, n, unit)        exactly n doubles (a Vec3, a double[3])
//   string(name, string)
//   column(name, vector<T>, unit, Extent)  T: double, uint8, uint32, uint64, string
//   fail(name, what)                     throws CheckpointError naming the file or buffer
//                                        and the field (name within the current group)
// `unit` is nullptr where none applies. Columns of one Extent must have one length.
#pragma once

#include "thermodem/checkpoints/checkpoint.hpp"
#include "thermodem/core/fnv1a.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace dem::checkpoint_fields {

// What a column's length counts; columns of the same extent must agree.
enum class Extent { free, elements, bonds, materials, breaks, fits, softening };
inline constexpr int kExtentCount = 7;

// Remembers the first column of each extent and names both columns on a mismatch.
class Extents {
 public:
  // An empty string when `n` agrees with the extent's first column, else the reason.
  std::string check(Extent e, const std::string& path, std::size_t n) {
    const auto k = static_cast<std::size_t>(e);
    if (e == Extent::free) return {};
    if (first_[k].empty()) {
      first_[k] = path;
      size_[k] = n;
      return {};
    }
    if (size_[k] == n) return {};
    return "inconsistent sizes: " + path + " has " + std::to_string(n) + " rows but " + first_[k] +
           " has " + std::to_string(size_[k]);
  }

 private:
  std::array<std::size_t, kExtentCount> size_{};
  std::array<std::string, kExtentCount> first_{};
};

// The checksum of both encodings (core/fnv1a.hpp).
using dem::fnv1a;
using dem::kFnvOffset;

// An enum or bool as a uint8 in [0, count), checked on reading.
template <class V, class E>
void small_integer(V& v, const char* name, E& value, unsigned count) {
  if constexpr (V::reading) {
    std::uint8_t x = 0;
    v.scalar(name, x, nullptr);
    if (x >= count)
      v.fail(name, "is " + std::to_string(x) + ", not a known value (0.." + std::to_string(count - 1) + ")");
    value = static_cast<std::remove_cv_t<E>>(x);
  } else {
    const auto x = static_cast<std::uint8_t>(value);
    v.scalar(name, x, nullptr);
  }
}

// One member of an array of structs as a column: get(row) returns a reference to it.
template <class V, class Rows, class Get>
void member_column(V& v, const char* name, Rows& rows, Get get, const char* unit, Extent e) {
  using T = std::remove_cv_t<std::remove_reference_t<decltype(get(rows[0]))>>;
  std::vector<T> col;
  if constexpr (!V::reading) {
    col.reserve(rows.size());
    for (const auto& r : rows) col.push_back(get(r));
  }
  v.column(name, col, unit, e);
  if constexpr (V::reading) {
    rows.resize(col.size());
    for (std::size_t k = 0; k < col.size(); ++k) get(rows[k]) = col[k];
  }
}

// A Vec3Array (or the x, y, z of a QuatArray) as columns <name>_x, _y, _z.
template <class V, class A>
void xyz_columns(V& v, const std::string& name, A& a, const char* unit, Extent e) {
  v.column((name + "_x").c_str(), a.x, unit, e);
  v.column((name + "_y").c_str(), a.y, unit, e);
  v.column((name + "_z").c_str(), a.z, unit, e);
}

// A store's array (core/element_store.hpp's StoreArray) as columns: a vector as <name>, a
// Vec3Array as <name>_x, _y, _z, a QuatArray as <name>_w, _x, _y, _z.
template <class V, class A>
void array_columns(V& v, const char* name, A& a, const char* unit, Extent e) {
  using T = std::remove_const_t<A>;
  if constexpr (std::is_same_v<T, Vec3Array> || std::is_same_v<T, QuatArray>) {
    if constexpr (std::is_same_v<T, QuatArray>) v.column((std::string(name) + "_w").c_str(), a.w, unit, e);
    xyz_columns(v, name, a, unit, e);
  } else {
    v.column(name, a, unit, e);
  }
}

// Whether the data being visited holds the fields that checkpoint format `version` added:
// always when writing and for a buffer (which holds this build's format only); for a file read
// by the HDF5 reader, when the file's format is `version` or later (format 3 files lack the
// rate controller's fields, which then keep their defaults: controller off, nothing ramped;
// formats 3 and 4 lack the failure rule's, which then keep theirs: the paper's rule, no
// fracture energy, no softening bond; and the materials' thermal properties, which read as 0;
// formats 3 to 5 lack the temperature field, which reads as empty: the uniform temperature;
// formats 3 to 6 lack the stepper's cracking measure, which reads as none yet; formats 3 to 7
// the faces' own surroundings inputs, which read as none: every face follows T_inf and h).
template <class V>
auto holds_fields_of(const V& v, std::uint32_t version, int) -> decltype(v.file_version(), bool()) {
  return v.file_version() >= version;
}
template <class V>
bool holds_fields_of(const V&, std::uint32_t, long) {
  return true;
}

template <class V, class C>
void visit_elements(V& v, C& el) {
  v.group("elements");
  for_each_element_array([&](const auto& f) { array_columns(v, f.name, el.*f.member, f.unit, Extent::elements); });
}

// Bond forces (no array holds them), the class table and the derived geometry are not state; a
// bond's constants derive from its ends' reference positions and radii and the materials
// (format version 2; version 1 stored them per bond).
template <class V, class C>
void visit_bonds(V& v, C& b) {
  v.group("bonds");
  for_each_bond_state_array([&](const auto& f) { array_columns(v, f.name, b.*f.member, f.unit, Extent::bonds); });
}

template <class V, class C>
void visit_engine(V& v, C& s) {
  v.group("engine");
  v.scalar("time_step_s", s.settings.integrator.time_step_s, "s");
  small_integer(v, "scheme", s.settings.integrator.scheme, 2);
  v.scalar("phi", s.settings.integrator.phi, nullptr);
  v.scalar("local_damping", s.settings.integrator.local_damping, nullptr);
  v.scalar("safety_factor_k", s.settings.safety_factor_k, nullptr);
  v.scalar("reference_temperature_K", s.settings.reference_temperature_K, "K");
  v.scalar("threads", s.settings.threads, nullptr);
  small_integer(v, "interface_bonds", s.settings.interface_bonds, 2);
  if (holds_fields_of(v, 5, 0)) {
    small_integer(v, "failure_rule", s.settings.failure_rule, kFailureRuleCount);
    v.scalar("nonlocal_radius_m", s.settings.nonlocal_radius_m, "m");
  }
  v.array("box_min", s.box_min.data(), 3, "m");
  v.array("box_max", s.box_max.data(), 3, "m");
  v.scalar("temperature_K", s.temperature_K, "K");
  v.scalar("iteration", s.iteration, nullptr);
  // The temperature per element (empty: uniform); format 5 and older files read as uniform.
  if (holds_fields_of(v, 6, 0)) v.column("temperature_field_K", s.temperature_field_K, "K", Extent::free);
}

template <class V, class C>
void visit_materials(V& v, C& s) {
  constexpr Extent M = Extent::materials;
  v.group("materials");
  auto& m = s.materials;
  member_column(v, "name", m, [](auto& r) -> auto& { return r.name; }, nullptr, M);
  member_column(v, "E_mu_Pa", m, [](auto& r) -> auto& { return r.E_mu_Pa; }, "Pa", M);
  member_column(v, "R_mu", m, [](auto& r) -> auto& { return r.R_mu; }, nullptr, M);
  member_column(v, "nu_mu", m, [](auto& r) -> auto& { return r.nu_mu; }, nullptr, M);
  member_column(v, "alpha_mu_per_K", m, [](auto& r) -> auto& { return r.alpha_mu_per_K; }, "1/K", M);
  member_column(v, "density_kg_per_m3", m, [](auto& r) -> auto& { return r.density_kg_per_m3; }, "kg/m^3", M);
  member_column(v, "sigma_f_mu_Pa", m, [](auto& r) -> auto& { return r.sigma_f_mu_Pa; }, "Pa", M);
  if (holds_fields_of(v, 5, 0)) {  // format 4 files: 0, not given
    member_column(v, "conductivity_W_per_m_K", m, [](auto& r) -> auto& { return r.conductivity_W_per_m_K; },
                  "W/(m K)", M);
    member_column(v, "specific_heat_J_per_kg_K", m, [](auto& r) -> auto& { return r.specific_heat_J_per_kg_K; },
                  "J/(kg K)", M);
  }
  if (holds_fields_of(v, 5, 0))
    member_column(v, "fracture_energy_J_per_m2", m, [](auto& r) -> auto& { return r.fracture_energy_J_per_m2; },
                  "J/m^2", M);
}

// The bonds in the softening law (core/bond_store.hpp's SofteningBond; `keep` is derived).
template <class V, class C>
void visit_softening(V& v, C& s) {
  constexpr Extent S = Extent::softening;
  auto& b = s.bonds.softening;
  member_column(v, "softening_bond", b, [](auto& r) -> auto& { return r.bond; }, nullptr, S);
  member_column(v, "softening_element", b, [](auto& r) -> auto& { return r.element; }, nullptr, S);
  member_column(v, "softening_peak_opening_m", b, [](auto& r) -> auto& { return r.peak_opening_m; }, "m", S);
  member_column(v, "softening_final_opening_m", b, [](auto& r) -> auto& { return r.final_opening_m; }, "m", S);
  member_column(v, "softening_max_opening_m", b, [](auto& r) -> auto& { return r.max_opening_m; }, "m", S);
}

template <class V, class C>
void visit_failure(V& v, C& s) {
  constexpr Extent B = Extent::breaks;
  v.group("failure");
  small_integer(v, "breaking", s.breaking, 2);
  auto& log = s.break_log;
  member_column(v, "iteration", log, [](auto& r) -> auto& { return r.iteration; }, nullptr, B);
  member_column(v, "temperature_K", log, [](auto& r) -> auto& { return r.temperature_K; }, "K", B);
  member_column(v, "element", log, [](auto& r) -> auto& { return r.element; }, nullptr, B);
  member_column(v, "bond", log, [](auto& r) -> auto& { return r.bond; }, nullptr, B);
  member_column(v, "position_x", log, [](auto& r) -> auto& { return r.position.data()[0]; }, "m", B);
  member_column(v, "position_y", log, [](auto& r) -> auto& { return r.position.data()[1]; }, "m", B);
  member_column(v, "position_z", log, [](auto& r) -> auto& { return r.position.data()[2]; }, "m", B);
  member_column(v, "hydrostatic_Pa", log, [](auto& r) -> auto& { return r.hydrostatic_Pa; }, "Pa", B);
  if (holds_fields_of(v, 5, 0)) visit_softening(v, s);
}

// K / U after a ramp's first break (core/temperature_ramp.hpp), in the current group.
template <class V, class K>
void visit_kinetic_ratio(V& v, K& k) {
  v.scalar("kinetic_ratio_peak", k.peak, nullptr);
  v.scalar("kinetic_ratio_sum", k.sum, nullptr);
  v.scalar("kinetic_ratio_n", k.n, nullptr);
}

// The stepper's thermal mode (stepper_state.hpp's ThermalStepping) and its inputs.
template <class V, class C>
void visit_thermal_stepping(V& v, C& s) {
  auto& th = s.settings.thermal;
  small_integer(v, "thermal", th.on, 2);
  v.scalar("thermal_time_step_s", th.time_step_s, "s");
  small_integer(v, "thermal_scheme", th.scheme, 2);
  v.scalar("thermal_iterations_per_step", th.iterations_per_step, nullptr);
  v.scalar("thermal_broken_conductance_fraction", th.broken_conductance_fraction, nullptr);
  small_integer(v, "thermal_faces", th.faces, 64);
  v.scalar("thermal_initial_T_K", th.initial_T_K, "K");
  v.scalar("input_T_inf_K", s.input_T_inf_K, "K");
  v.scalar("input_h_W_per_m2_K", s.input_h_W_per_m2_K, "W/(m^2 K)");
}

template <class V, class C>
void visit_stepper(V& v, C& s) {
  v.group("stepper");
  v.scalar("max_dT_per_iteration_K", s.settings.max_dT_per_iteration_K, "K");
  small_integer(v, "relaxation", s.settings.relaxation, kRelaxationCount);
  v.scalar("relax_sigma_tolerance_Pa", s.settings.relax_sigma_tolerance_Pa, "Pa");
  v.scalar("relax_eps_tolerance", s.settings.relax_eps_tolerance, nullptr);
  v.scalar("relax_max_iterations", s.settings.relax_max_iterations, nullptr);
  small_integer(v, "boundary", s.settings.boundary, 2);
  if (holds_fields_of(v, 4, 0)) {
    v.scalar("ramp_control_kinetic_ratio", s.settings.ramp_control.kinetic_ratio, nullptr);
    v.scalar("ramp_control_min_fraction", s.settings.ramp_control.min_fraction, nullptr);
  }
  v.scalar("master_time_s", s.master_time_s, "s");
  v.scalar("input_T_K", s.input_T_K, "K");
  v.array("input_eps", s.input_eps, 3, nullptr);
  v.array("reference_length", s.reference_length.data(), 3, "m");
  // The ramp under way: it continues across advances and restarts.
  v.scalar("ramp_anchor_K", s.ramp_anchor_K, "K");
  v.scalar("ramp_increments", s.ramp_increments, nullptr);
  if constexpr (V::reading) {
    std::int32_t d = 0;
    v.scalar("ramp_direction", d, nullptr);
    if (d < -1 || d > 1) v.fail("ramp_direction", "is " + std::to_string(d) + ", not -1, 0 or 1");
    s.ramp_direction = static_cast<std::int8_t>(d);
  } else {
    const std::int32_t d = s.ramp_direction;
    v.scalar("ramp_direction", d, nullptr);
  }
  if (holds_fields_of(v, 4, 0)) v.scalar("ramp_energy_J", s.ramp_energy_J, "J");
  if (holds_fields_of(v, 7, 0)) {  // the cracking measure; format 6 and older: none yet
    v.scalar("broken_start", s.broken_start, nullptr);
    small_integer(v, "cracked", s.cracked, 2);
    visit_kinetic_ratio(v, s.kinetic_ratio);
    v.scalar("cracking_iterations", s.cracking_iterations, nullptr);
    visit_thermal_stepping(v, s);
  }
  if (holds_fields_of(v, 8, 0)) {  // each face's own surroundings; format 7 and older: none (follow)
    v.array("input_face_T_inf_K", s.input_faces.T_inf_K, kFaceCount, "K");
    v.array("input_face_h_W_per_m2_K", s.input_faces.h_W_per_m2_K, kFaceCount, "W/(m^2 K)");
  }

  // The history itself is not here (its cost would grow with the run): its digest is.
  v.scalar("history_records", s.history.records, nullptr);
  v.scalar("history_checksum", s.history.checksum, nullptr);
}

template <class V, class C>
void visit_stage(V& v, C& s) {
  constexpr Extent F = Extent::fits;
  v.group("stage");
  small_integer(v, "kind", s.kind, kStageKindCount);
  v.scalar("step", s.step, nullptr);
  v.scalar("first_iteration", s.first_iteration, nullptr);
  v.scalar("T_start_K", s.T_start_K, "K");
  v.array("length_start", s.length_start.data(), 3, "m");
  v.scalar("broken_start", s.broken_start, nullptr);
  auto& f = s.fits;
  member_column(v, "fit_n", f, [](auto& r) -> auto& { return r.n; }, nullptr, F);
  member_column(v, "fit_sx", f, [](auto& r) -> auto& { return r.sx; }, nullptr, F);
  member_column(v, "fit_sxx", f, [](auto& r) -> auto& { return r.sxx; }, nullptr, F);
  member_column(v, "fit_sy_x", f, [](auto& r) -> auto& { return r.sy.data()[0]; }, nullptr, F);
  member_column(v, "fit_sy_y", f, [](auto& r) -> auto& { return r.sy.data()[1]; }, nullptr, F);
  member_column(v, "fit_sy_z", f, [](auto& r) -> auto& { return r.sy.data()[2]; }, nullptr, F);
  member_column(v, "fit_sxy_x", f, [](auto& r) -> auto& { return r.sxy.data()[0]; }, nullptr, F);
  member_column(v, "fit_sxy_y", f, [](auto& r) -> auto& { return r.sxy.data()[1]; }, nullptr, F);
  member_column(v, "fit_sxy_z", f, [](auto& r) -> auto& { return r.sxy.data()[2]; }, nullptr, F);
  v.scalar("first_break_T_K", s.first_break_T_K, "K");
  if (holds_fields_of(v, 4, 0)) {
    v.scalar("ramp_end_step", s.ramp_end_step, nullptr);
    v.scalar("ramp_grid", s.ramp_grid, nullptr);
    v.scalar("ramp_energy_J", s.ramp_energy_J, "J");
    v.scalar("slow_steps", s.slow_steps, nullptr);
    visit_kinetic_ratio(v, s.kinetic_ratio);
  }
  small_integer(v, "holding", s.holding, 2);
  v.scalar("hold_step", s.hold_step, nullptr);
  small_integer(v, "breaking_before", s.breaking_before, 2);
  v.array("eps", s.eps.data(), 3, nullptr);
  v.array("eps_peak", s.eps_peak.data(), 3, nullptr);
  v.scalar("peak_Pa", s.peak_Pa, "Pa");
  small_integer(v, "failed", s.failed, 2);
  v.scalar("sigma_f_M_Pa", s.sigma_f_M_Pa, "Pa");
  v.scalar("strain_at_peak", s.strain_at_peak, nullptr);
  v.scalar("master_time_s", s.master_time_s, "s");
  v.scalar("T_min_K", s.T_min_K, "K");
  v.scalar("T_max_K", s.T_max_K, "K");
  v.scalar("records_start", s.records_start, nullptr);
  if (holds_fields_of(v, 6, 0)) v.scalar("first_break_time_s", s.first_break_time_s, "s");
}

// Every field of a checkpoint but format_version (the encodings' own header), in file order.
template <class V, class C>
void visit(V& v, C& c) {
  static_assert(std::is_same_v<std::remove_const_t<C>, Checkpoint>);
  v.root_string("code_version", c.code_version);
  visit_elements(v, c.engine.elements);
  visit_bonds(v, c.engine.bonds);
  visit_engine(v, c.engine);
  visit_materials(v, c.engine);
  v.group("faces");
  for (int f = 0; f < kFaceCount; ++f)
    v.column(kFaceNames[f], c.engine.faces[static_cast<std::size_t>(f)], nullptr, Extent::free);
  visit_failure(v, c.engine);
  visit_stepper(v, c.stepper);
  visit_stage(v, c.stage);
  v.group("scenario");
  v.string("name", c.scenario_name);
  v.string("text", c.scenario_text);
  v.group("run");
  v.scalar("stage_index", c.run.stage_index, nullptr);
  v.string("results", c.run.results);
  v.scalar("timeseries_bytes", c.run.timeseries.bytes, nullptr);
  v.scalar("timeseries_checksum", c.run.timeseries.checksum, nullptr);
  v.scalar("history_bytes", c.run.history.bytes, nullptr);
  v.scalar("history_checksum", c.run.history.checksum, nullptr);
  v.group("meta");
  v.string("created_utc", c.meta.created_utc);
  v.string("host", c.meta.host);
  v.string("run_directory", c.meta.run_directory);
  v.scalar("wall_seconds", c.meta.wall_seconds, "s");
  v.string("scenario_directory", c.meta.scenario_directory);
  v.string("run_id", c.meta.run_id);
}

// The cross references of a checkpoint (bond ends, material and face indices, flags): an
// empty string when they hold, else the first violation, named by its dataset path.
std::string find_inconsistency(const Checkpoint& c);

}  // namespace dem::checkpoint_fields
