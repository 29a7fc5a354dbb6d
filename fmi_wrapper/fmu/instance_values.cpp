// fmu::Instance: getting and setting the variables of the table (fmu/variables.hpp), with
// their types, modes and ranges (the stepper settings' from stepper/stepper_settings.hpp).
#include "fmu/instance.hpp"

#include "fmu/outputs.hpp"
#include "thermodem/core/number_text.hpp"
#include "thermodem/core/thread_team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace thermodem::fmu {

std::optional<double> Instance::real_value(std::uint32_t r) const {
  switch (r) {
    case vr::T: return inputs_.T_K;
    case vr::eps_xx_imposed: return inputs_.eps[0];
    case vr::eps_yy_imposed: return inputs_.eps[1];
    case vr::eps_zz_imposed: return inputs_.eps[2];
    case vr::T_inf: return inputs_.T_inf_K;
    case vr::h: return inputs_.h_W_per_m2_K;
    default:
      if (const auto fi = face_input(r)) return (fi->h ? inputs_.faces.h_W_per_m2_K : inputs_.faces.T_inf_K)[fi->face];
      if (const dem::StepperSettingSpec* spec = stepper_setting(r)) return dem::value_of(parameters_.stepper, *spec);
      if (const auto v = output_value(r, outputs_); v && v->type == Type::real) return v->real;
      return std::nullopt;
  }
}

std::optional<std::int32_t> Instance::integer_value(std::uint32_t r) const {
  auto clamp = [](std::uint64_t x) {
    return static_cast<std::int32_t>(std::min<std::uint64_t>(x, std::numeric_limits<std::int32_t>::max()));
  };
  switch (r) {
    case vr::seed: return parameters_.seed;
    case vr::threads: return parameters_.threads;
    default:
      if (const dem::StepperSettingSpec* spec = stepper_setting(r))
        return static_cast<std::int32_t>(dem::value_of(parameters_.stepper, *spec));  // <= int32 max: its range
      if (const auto v = output_value(r, outputs_); v && v->type == Type::integer) return clamp(v->integer);
      return std::nullopt;
  }
}

namespace {
const char* type_name(Type t) { return t == Type::real ? "Real/Float64" : t == Type::integer ? "Integer/Int32" : "String"; }
}  // namespace

const Variable* Instance::typed_variable(const char* fn, std::uint32_t vr, Type type) {
  const Variable* v = find_variable(vr);
  if (!v) {
    error(fn, "unknown value reference " + std::to_string(vr));
    return nullptr;
  }
  if (v->type != type) {
    error(fn, "value reference " + std::to_string(vr) + " (" + v->name + ") is of type " + type_name(v->type) +
                  ", not " + type_name(type));
    return nullptr;
  }
  return v;
}

#define THERMODEM_CHECK_GET(TYPE)                                                                         \
  if (!require_mode(fn, {Mode::initialization, Mode::step, Mode::terminated, Mode::error})) return Status::error; \
  if (n > 0 && (!vrs || !out)) return error(fn, "null value reference or value array");                  \
  for (std::size_t k = 0; k < n; ++k) {                                                                   \
    const Variable* v = typed_variable(fn, vrs[k], TYPE);                                                 \
    if (!v) return Status::error;                                                                         \
    if (v->causality == Causality::output && mode_ == Mode::initialization && (stale_ || !stepper_)) {    \
      try {                                                                                               \
        build();                                                                                          \
      } catch (const std::exception& e) {                                                                 \
        stepper_.reset();                                                                                 \
        stale_ = true;                                                                                    \
        return error(fn, std::string("cannot build the sample for output ") + v->name + ": " + e.what()); \
      }                                                                                                   \
    }                                                                                                     \
  }

Status Instance::get_real(const char* fn, const std::uint32_t vrs[], std::size_t n, double out[]) {
  THERMODEM_CHECK_GET(Type::real)
  for (std::size_t k = 0; k < n; ++k) out[k] = *real_value(vrs[k]);
  return Status::ok;
}

Status Instance::get_integer(const char* fn, const std::uint32_t vrs[], std::size_t n, std::int32_t out[]) {
  THERMODEM_CHECK_GET(Type::integer)
  for (std::size_t k = 0; k < n; ++k) out[k] = *integer_value(vrs[k]);
  return Status::ok;
}

Status Instance::get_string(const char* fn, const std::uint32_t vrs[], std::size_t n, const char* out[]) {
  THERMODEM_CHECK_GET(Type::string)
  string_buffer_.clear();
  string_buffer_.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    string_buffer_.push_back(vrs[k] == vr::scenario   ? parameters_.scenario
                             : vrs[k] == vr::boundary ? dem::boundary_name(parameters_.stepper.boundary)
                                                      : dem::relaxation_name(parameters_.stepper.relaxation));
  for (std::size_t k = 0; k < n; ++k) out[k] = string_buffer_[k].c_str();
  return Status::ok;
}
#undef THERMODEM_CHECK_GET

const dem::StepperSettingSpec* Instance::stepper_setting(std::uint32_t r) {
  const Variable* v = find_variable(r);
  return v && v->causality == Causality::parameter ? dem::find_stepper_setting(v->name) : nullptr;
}

Status Instance::set_stepper_setting(const char* fn, std::uint32_t r, double x) {
  const dem::StepperSettingSpec* spec = stepper_setting(r);
  if (!spec) return error(fn, "value reference " + std::to_string(r) + " cannot be set");
  if (const std::string why = dem::range_error(*spec, x); !why.empty()) return error(fn, std::string(spec->fmu_name) + " " + why);
  dem::assign(parameters_.stepper, *spec, x);
  stale_ = true;
  return Status::ok;
}

Status Instance::check_set(const char* fn, const Variable& v) {
  if (v.causality == Causality::output)
    return error(fn, std::string("'") + v.name + "' is an output and cannot be set");
  if (v.causality == Causality::parameter) {
    if (!require_mode(fn, {Mode::instantiated, Mode::initialization})) return Status::error;
  } else if (!require_mode(fn, {Mode::instantiated, Mode::initialization, Mode::step})) {
    return Status::error;
  }
  return Status::ok;
}

namespace {
// A set call changes every value it names, or none: when one is refused, the parameters, inputs
// and staleness before the call come back (FMI: an erroneous call leaves the instance as it was).
template <class Set>
Status all_or_nothing(Parameters& parameters, Inputs& inputs, bool& stale, Set&& set) {
  const Parameters p = parameters;
  const Inputs i = inputs;
  const bool s = stale;
  const Status status = set();
  if (status != Status::ok) parameters = p, inputs = i, stale = s;
  return status;
}
}  // namespace

#define THERMODEM_CHECK_SET(TYPE)                                                                       \
  if (n > 0 && (!vrs || !in)) return error(fn, "null value reference or value array");                 \
  for (std::size_t k = 0; k < n; ++k) {                                                                 \
    const Variable* v = typed_variable(fn, vrs[k], TYPE);                                               \
    if (!v) return Status::error;                                                                       \
    if (check_set(fn, *v) != Status::ok) return Status::error;                                          \
  }

Status Instance::set_real(const char* fn, const std::uint32_t vrs[], std::size_t n, const double in[]) {
  THERMODEM_CHECK_SET(Type::real)
  return all_or_nothing(parameters_, inputs_, stale_, [&] {
    for (std::size_t k = 0; k < n; ++k) {
      const double x = in[k];
      const std::uint32_t r = vrs[k];
      const std::string name = find_variable(r)->name;
      if (!std::isfinite(x)) return error(fn, name + " must be finite, got " + dem::shortest_text(x));
      switch (r) {
        case vr::T:
          if (!(x > 0)) return error(fn, "T must be > 0 K, got " + dem::shortest_text(x));
          inputs_.T_K = x;
          break;
        case vr::eps_xx_imposed:
        case vr::eps_yy_imposed:
        case vr::eps_zz_imposed:
          if (!(std::fabs(x) < 0.1)) return error(fn, name + " must be below 0.1 in magnitude, got " + dem::shortest_text(x));
          inputs_.eps[r - vr::eps_xx_imposed] = x;
          break;
        case vr::T_inf:
          if (!(x > 0)) return error(fn, "T_inf must be > 0 K, got " + dem::shortest_text(x));
          inputs_.T_inf_K = x;
          break;
        case vr::h:
          if (!(x >= 0)) return error(fn, "h must be >= 0 W/(m2.K), got " + dem::shortest_text(x));
          inputs_.h_W_per_m2_K = x;
          break;
        default:
          if (const auto fi = face_input(r)) {
            if (const std::string why = face_input_error(fi->face, fi->h, x); !why.empty()) return error(fn, why);
            (fi->h ? inputs_.faces.h_W_per_m2_K : inputs_.faces.T_inf_K)[fi->face] = x;
          } else if (const Status s = set_stepper_setting(fn, r, x); s != Status::ok) {
            return s;
          }
      }
    }
    return Status::ok;
  });
}

// A face's own input checked against the stepper's faces in convection once the stepper is
// built; before, its range only (the check against the faces comes at ExitInitializationMode).
std::string Instance::face_input_error(int f, bool h, double x) const {
  dem::ThermalStepping any;  // thermal, every face in convection: the range alone
  any.on = true;
  any.faces = 0x3f;
  const bool built = stepper_ && !stale_;
  return dem::face_input_error(built ? stepper_->state().settings.thermal : any, f, h, x);
}

Status Instance::check_face_inputs(const char* fn) {
  for (const bool h : {false, true})
    for (int f = 0; f < dem::kFaceCount; ++f)
      if (const std::string why = face_input_error(f, h, (h ? inputs_.faces.h_W_per_m2_K : inputs_.faces.T_inf_K)[f]);
          !why.empty())
        return error(fn, why);
  return Status::ok;
}

Status Instance::set_integer(const char* fn, const std::uint32_t vrs[], std::size_t n, const std::int32_t in[]) {
  THERMODEM_CHECK_SET(Type::integer)
  return all_or_nothing(parameters_, inputs_, stale_, [&] {
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t x = in[k];
      switch (vrs[k]) {
        case vr::seed:
          if (x < 0) return error(fn, "seed must be >= 0, got " + std::to_string(x));
          parameters_.seed = x;
          break;
        case vr::threads:
          if (x < 0 || x > dem::kMaxThreads)
            return error(fn, "threads must be in [0, " + std::to_string(dem::kMaxThreads) + "], got " + std::to_string(x));
          parameters_.threads = x;
          break;
        default:
          if (const Status s = set_stepper_setting(fn, vrs[k], x); s != Status::ok) return s;
      }
      stale_ = true;
    }
    return Status::ok;
  });
}

Status Instance::set_string(const char* fn, const std::uint32_t vrs[], std::size_t n, const char* const in[]) {
  THERMODEM_CHECK_SET(Type::string)
  return all_or_nothing(parameters_, inputs_, stale_, [&] {
    for (std::size_t k = 0; k < n; ++k) {
      if (!in[k]) return error(fn, std::string("null string for ") + find_variable(vrs[k])->name);
      const std::string x = in[k];
      if (vrs[k] == vr::boundary) {
        if (!dem::boundary_from_name(x, parameters_.stepper.boundary))
          return error(fn, "boundary must be " + dem::boundary_choices() + ", got '" + x + "'");
      } else if (vrs[k] == vr::relaxation) {
        if (!dem::relaxation_from_name(x, parameters_.stepper.relaxation))
          return error(fn, "relaxation must be " + dem::relaxation_choices() + ", got '" + x + "'");
      } else {
        if (x.empty()) return error(fn, "scenario must not be empty");
        parameters_.scenario = x;
      }
      stale_ = true;
    }
    return Status::ok;
  });
}
#undef THERMODEM_CHECK_SET

}  // namespace thermodem::fmu
