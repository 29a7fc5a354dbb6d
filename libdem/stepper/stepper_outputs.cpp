#include "thermodem/stepper/stepper_outputs.hpp"

namespace dem {
namespace {

using O = StepperOutputs;
constexpr auto R = OutputKind::real;
constexpr auto C = OutputKind::count;

double damage(const O& o) {
  return o.bonds ? static_cast<double>(o.broken_bonds) / static_cast<double>(o.bonds) : 0.0;
}

}  // namespace

const std::array<StepperOutputSpec, kStepperOutputCount>& stepper_output_specs() {
  static const std::array<StepperOutputSpec, kStepperOutputCount> table = {{
      {"sigma_xx", "Pa", R, false, "Macroscopic stress xx from the face forces",
       [](const O& o) { return o.sigma_Pa[0]; }, nullptr},
      {"sigma_yy", "Pa", R, false, "Macroscopic stress yy from the face forces",
       [](const O& o) { return o.sigma_Pa[1]; }, nullptr},
      {"sigma_zz", "Pa", R, false, "Macroscopic stress zz from the face forces",
       [](const O& o) { return o.sigma_Pa[2]; }, nullptr},
      {"eps_xx", "1", R, false, "Macroscopic strain xx from the box lengths, against the state at initialization",
       [](const O& o) { return o.eps[0]; }, nullptr},
      {"eps_yy", "1", R, false, "Macroscopic strain yy from the box lengths, against the state at initialization",
       [](const O& o) { return o.eps[1]; }, nullptr},
      {"eps_zz", "1", R, false, "Macroscopic strain zz from the box lengths, against the state at initialization",
       [](const O& o) { return o.eps[2]; }, nullptr},
      {"broken_bonds", "", C, true, "Number of broken bonds", nullptr,
       [](const O& o) { return o.broken_bonds; }},
      {"bonds", "", C, true, "Number of bonds", nullptr, [](const O& o) { return o.bonds; }},
      {"damage", "1", R, false, "Damage: broken bonds / bonds", damage, nullptr},
      {"crack_area_density", "1/m", R, false,
       "Crack surface per volume S_c: the broken bonds' Voronoi facet areas over the sample's volume",
       [](const O& o) { return o.crack_area_density_per_m; }, nullptr},
      {"T_sample", "K", R, false, "Temperature of the sample at the end of the step",
       [](const O& o) { return o.T_K; }, nullptr},
      {"iterations", "", C, true, "DEM iterations run since the sample was built", nullptr,
       [](const O& o) { return o.iteration; }},
      {"softening_bonds", "", C, true,
       "Bonds in the softening law (failure.rule softening: past onset, not yet broken; 0 under the other rules)",
       nullptr, [](const O& o) { return o.softening_bonds; }},
      {"cracking_kinetic_ratio", "1", R, false,
       "Mean K/U (kinetic over the bonds' elastic energy) over the ramps since the first break, sampled as a "
       "dilatometry samples it (guards.cracking_kinetic_ratio); 0 before a break",
       [](const O& o) { return o.cracking_kinetic_ratio; }, nullptr},
      {"T_mean", "K", R, false,
       "Mean temperature of the sample (thermal mode: of its field, weighted by the element volumes; else T_sample)",
       [](const O& o) { return o.T_K; }, nullptr},
      {"T_min", "K", R, false, "Lowest element temperature (thermal mode; else T_sample)",
       [](const O& o) { return o.T_min_K; }, nullptr},
      {"T_max", "K", R, false, "Highest element temperature (thermal mode; else T_sample)",
       [](const O& o) { return o.T_max_K; }, nullptr},
      {"T_face_mean", "K", R, false,
       "Mean temperature of the elements on the six box faces, each weighted by its cell's share of them (thermal "
       "mode; else T_sample)",
       [](const O& o) { return o.T_face_K; }, nullptr},
      {"dissipated_crack_area_density", "1/m", R, false,
       "Crack surface per volume S_G that the dissipated fracture energy stands for: S_c plus each softening "
       "bond's facet area times the share of its G_f A dissipated (equals S_c under the paper's and the "
       "nonlocal rules)",
       [](const O& o) { return o.dissipated_crack_area_density_per_m; }, nullptr},
  }};
  return table;
}

const StepperOutputSpec* find_stepper_output(const std::string& name) {
  for (const StepperOutputSpec& s : stepper_output_specs())
    if (name == s.name) return &s;
  return nullptr;
}

const char* output_kind_name(OutputKind kind) { return kind == OutputKind::count ? "Integer" : "Real"; }

}  // namespace dem
