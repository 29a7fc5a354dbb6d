#include "fmu/variables.hpp"

#include "thermodem/core/fnv1a.hpp"
#include "thermodem/core/number_text.hpp"
#include "thermodem/stepper/stepper_outputs.hpp"
#include "thermodem/stepper/stepper_settings.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace thermodem::fmu {
namespace {

// A stepper setting's row: its start and range from stepper/stepper_settings.hpp (an open
// lower bound as the least value above it: FMI's min is inclusive).
Variable setting(std::uint32_t r, Type type, const char* fmu_name, const char* description) {
  const dem::StepperSettingSpec& spec = *dem::find_stepper_setting(fmu_name);
  Variable v{r, spec.fmu_name, Causality::parameter, Variability::fixed, Initial::exact, type,
             type == Type::real ? spec.unit : "", dem::default_text(spec), description};
  v.min = dem::shortest_text(dem::least_allowed(spec));
  if (std::isfinite(spec.upper)) v.max = dem::shortest_text(spec.upper);
  return v;
}

// The value reference of each of the stepper's outputs (stepper/stepper_outputs.hpp), in vr::.
std::uint32_t output_reference(const char* name) {
  static const std::pair<const char*, std::uint32_t> refs[] = {
      {"sigma_xx", vr::sigma_xx}, {"sigma_yy", vr::sigma_yy}, {"sigma_zz", vr::sigma_zz},
      {"eps_xx", vr::eps_xx}, {"eps_yy", vr::eps_yy}, {"eps_zz", vr::eps_zz},
      {"broken_bonds", vr::broken_bonds}, {"bonds", vr::bonds}, {"damage", vr::damage},
      {"crack_area_density", vr::crack_area_density}, {"T_sample", vr::T_sample},
      {"iterations", vr::iterations}, {"softening_bonds", vr::softening_bonds},
      {"cracking_kinetic_ratio", vr::cracking_kinetic_ratio}, {"T_mean", vr::T_mean}, {"T_min", vr::T_min},
      {"T_max", vr::T_max}, {"T_face_mean", vr::T_face_mean},
      {"dissipated_crack_area_density", vr::dissipated_crack_area_density}};
  for (const auto& [n, r] : refs)
    if (std::strcmp(n, name) == 0) return r;
  throw std::logic_error(std::string("the stepper's output ") + name + " has no value reference in fmu/variables.cpp");
}

// A stepper output's row: name, unit, kind and meaning from the stepper's table.
Variable output(const dem::StepperOutputSpec& spec) {
  const bool count = spec.kind == dem::OutputKind::count;
  return {output_reference(spec.name), spec.name, Causality::output,
          spec.discrete ? Variability::discrete : Variability::continuous, Initial::calculated,
          count ? Type::integer : Type::real, spec.unit, "", spec.meaning};
}

// The twelve face inputs' rows (vr::T_inf_face, vr::h_face): start at the follow values.
void add_face_inputs(std::vector<Variable>& table) {
  static const auto text = [] {
    std::vector<std::string> t;  // name, description; T_inf's six, then h's
    for (const bool h : {false, true})
      for (int f = 0; f < dem::kFaceCount; ++f) {
        t.push_back(dem::face_input_name(f, h));
        t.push_back(std::string("Thermal mode: face ") + dem::kFaceNames[f] + "'s own " +
                    (h ? "heat transfer coefficient, >= 0, replacing h there; -1 (the start): the face follows h"
                       : "surroundings' temperature, > 0, replacing T_inf there; 0 (the start): the face follows T_inf") +
                    ". Only for a face the scenario's stepper.thermal.faces lists; else only the start value is taken");
      }
    return t;
  }();
  for (const bool h : {false, true})
    for (int f = 0; f < dem::kFaceCount; ++f) {
      const std::size_t k = 2 * (static_cast<std::size_t>(h) * dem::kFaceCount + f);
      Variable v{(h ? vr::h_face : vr::T_inf_face) + static_cast<std::uint32_t>(f), text[k].c_str(), Causality::input,
                 Variability::continuous, Initial::none, Type::real, h ? "W/(m2.K)" : "K",
                 dem::shortest_text(h ? dem::kFollowH : dem::kFollowT_inf_K), text[k + 1].c_str()};
      v.min = v.start;
      table.push_back(v);
    }
}

}  // namespace

std::optional<FaceInputRef> face_input(std::uint32_t r) {
  if (r < vr::T_inf_face || r >= vr::h_face + dem::kFaceCount) return std::nullopt;
  const bool h = r >= vr::h_face;
  return FaceInputRef{static_cast<int>(r - (h ? vr::h_face : vr::T_inf_face)), h};
}

const std::vector<Variable>& variables() {
  using C = Causality;
  using V = Variability;
  using I = Initial;
  using Y = Type;
  static const std::vector<Variable> table = [] {
    std::vector<Variable> table = {
        {vr::T, "T", C::input, V::continuous, I::none, Y::real, "K", "723.15",
         "Temperature the sample is ramped to during the next step (at most max_dT_per_iteration per DEM iteration)"},
        {vr::T_inf, "T_inf", C::input, V::continuous, I::none, Y::real, "K", "293.15",
         "Thermal mode (the scenario's stepper.thermal): the surroundings' temperature of the faces in convection"},
        {vr::h, "h", C::input, V::continuous, I::none, Y::real, "W/(m2.K)", "0",
         "Thermal mode: the heat transfer coefficient of the faces in convection (0: adiabatic), >= 0"},
        {vr::eps_xx_imposed, "eps_xx_imposed", C::input, V::continuous, I::none, Y::real, "1", "0",
         "Imposed macroscopic strain xx (boundary = imposed_strain), |eps| < 0.1"},
        {vr::eps_yy_imposed, "eps_yy_imposed", C::input, V::continuous, I::none, Y::real, "1", "0",
         "Imposed macroscopic strain yy (boundary = imposed_strain), |eps| < 0.1"},
        {vr::eps_zz_imposed, "eps_zz_imposed", C::input, V::continuous, I::none, Y::real, "1", "0",
         "Imposed macroscopic strain zz (boundary = imposed_strain), |eps| < 0.1"},
        {vr::scenario, "scenario", C::parameter, V::fixed, I::exact, Y::string, "", "scenario.yaml",
         "Scenario YAML (sample, materials, integrator); a relative path is resolved in the FMU's resources folder"},
        {vr::boundary, "boundary", C::parameter, V::fixed, I::exact, Y::string, "", "free",
         "Faces: free (traction-free) or imposed_strain (eps_*_imposed displace the face sets)"},
        {vr::seed, "seed", C::parameter, V::fixed, I::exact, Y::integer, "", "0",
         "Scenario seed (packing and inclusion placement); 0 keeps the scenario's own seed"},
        setting(vr::max_dT_per_iteration, Y::real, "max_dT_per_iteration",
         "Temperature increment per DEM iteration of the ramp to T; the ramp goes on across steps, so a schedule costs "
         "|dT| / max_dT_per_iteration iterations whatever the step size"),
        {vr::relaxation, "relaxation", C::parameter, V::fixed, I::exact, Y::string, "",
         dem::relaxation_name(dem::StepperSettings{}.relaxation),
         "When a step relaxes after its ramp: none (outputs along the ramp, the direct run's), hold (only in a step "
         "that holds T: a dwell), every_step (after every ramp); until sigma and eps change per iteration by at most "
         "relax_sigma_tolerance and relax_eps_tolerance in 30 iterations in a row, at most relax_max_iterations"},
        setting(vr::relax_sigma_tolerance, Y::real, "relax_sigma_tolerance",
         "Relaxation criterion: largest change of sigma_xx, sigma_yy, sigma_zz per DEM iteration"),
        setting(vr::relax_eps_tolerance, Y::real, "relax_eps_tolerance",
         "Relaxation criterion: largest change of eps_xx, eps_yy, eps_zz per DEM iteration"),
        setting(vr::relax_max_iterations, Y::integer, "relax_max_iterations",
         "Cap on the relaxation iterations of one step"),
        {vr::threads, "threads", C::parameter, V::fixed, I::exact, Y::integer, "", "0",
         "threads of this instance's engine: at most N, as many as measure fastest (0: up to OMP_NUM_THREADS, "
         "else all cores), as the CLI's --threads; results do not depend on it"},
    };
    add_face_inputs(table);
    for (const dem::StepperOutputSpec& spec : dem::stepper_output_specs()) table.push_back(output(spec));
    return table;
  }();
  return table;
}

const Variable* find_variable(std::uint32_t r) {
  for (const Variable& v : variables())
    if (v.vr == r) return &v;
  return nullptr;
}

const std::vector<UnitDefinition>& units() {
  static const std::vector<UnitDefinition> u = {{"K", 0, 0, 0, 1}, {"Pa", 1, -1, -2, 0}, {"1", 0, 0, 0, 0}, {"1/m", 0, -1, 0, 0}, {"W/(m2.K)", 1, 0, -3, -1}};
  return u;
}

const std::vector<std::string>& log_categories() {
  static const std::vector<std::string> c = {"logStatusError", "logStatusWarning", "logEvents", "logAll"};
  return c;
}

std::string instantiation_token() {
  std::uint64_t h = dem::kFnvOffset;  // FNV-1a 64 of the strings, each ended by a 0xff byte
  auto mix = [&](const std::string& s) {
    static const unsigned char end = 0xff;
    h = dem::fnv1a(&end, 1, dem::fnv1a(s.data(), s.size(), h));
  };
  mix(THERMODEM_VERSION);
  for (const Variable& v : variables()) {
    mix(std::to_string(v.vr));
    mix(v.name);
    mix(std::to_string(static_cast<int>(v.causality)) + std::to_string(static_cast<int>(v.variability)) +
        std::to_string(static_cast<int>(v.initial)) + std::to_string(static_cast<int>(v.type)));
    mix(v.unit);
    mix(v.start);
    mix(v.min);
    mix(v.max);
  }
  const std::uint64_t h2 = h * 0x9E3779B97F4A7C15ull ^ (h >> 29);
  char buf[48];
  std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(h >> 32),
                static_cast<unsigned>((h >> 16) & 0xffff), static_cast<unsigned>(h & 0xffff),
                static_cast<unsigned>(h2 >> 48), static_cast<unsigned long long>(h2 & 0xffffffffffffull));
  return buf;
}

}  // namespace thermodem::fmu
