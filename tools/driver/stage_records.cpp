#include "driver/stage_records.hpp"

#include "driver/run.hpp"  // fabric_json()

namespace thermodem {

using nlohmann::json;

namespace {

json vec3_json(const dem::Vec3& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"mean", v.mean()}};
}

}  // namespace

json dilatometry_json(const dem::DilatometryResult& r, const dem::DilatometryStage& d) {
  json j = {{"type", "dilatometry"},   {"T_start_K", r.T_start_K},
            {"T_end_K", r.T_end_K},    {"alpha_M_per_K", vec3_json(r.alpha_M)},
            {"L_start_m", vec3_json(r.length_start)}, {"L_end_m", vec3_json(r.length_end)},
            {"residual_force_ratio", r.residual_force_ratio}, {"iterations", r.iterations},
            {"broken_bonds", r.broken_end - r.broken_start},
            {"hydrostatic_stress_Pa", {{"matrix", r.hydrostatic_matrix_Pa}, {"inclusion", r.hydrostatic_inclusion_Pa},
                                        {"inclusion_core", r.hydrostatic_inclusion_core_Pa}}}};
  if (r.broken_end > r.broken_start) j["first_break_T_K"] = r.first_break_T_K;
  if (r.kinetic_ratio_samples > 0)  // K / U over the ramp after the first break (guards.cracking_kinetic_ratio)
    j["cracking_kinetic_ratio"] = {{"mean", r.kinetic_ratio_mean}, {"peak", r.kinetic_ratio_peak},
                                   {"samples", r.kinetic_ratio_samples}};
  json fits = json::array();
  for (const dem::AlphaFitResult& f : r.fits)
    fits.push_back({{"key", f.fit.key}, {"from_K", f.fit.from_K}, {"to_K", f.fit.to_K},
                    {"alpha_M_per_K", vec3_json(f.alpha_M)}, {"points", f.points}});
  j["fits"] = fits;
  if (d.control.on())
    j["rate_control"] = {{"ramp_iterations", r.ramp_iterations},
                         {"slow_iterations", r.slow_iterations},
                         {"kinetic_ratio_peak", r.kinetic_ratio_peak},
                         {"kinetic_ratio_mean", r.kinetic_ratio_mean}};
  return j;
}

json tensile_json(const dem::TensileResult& r, const dem::TensileStage& t) {
  json j = {{"type", "tensile"},          {"E_M_Pa", r.E_M_Pa},
            {"E_M_fit_Pa", r.E_M_fit_Pa}, {"nu_M", r.nu_M},
            {"nu_M_y", r.nu_My},          {"nu_M_z", r.nu_Mz},
            {"strain_xx", r.strain_xx},   {"stress_xx_Pa", r.stress_xx_Pa},
            {"iterations", r.iterations}, {"frozen", t.frozen},
            {"failed", r.failed},         {"broken_bonds", r.broken_bonds}};
  if (r.failed) {
    j["sigma_f_M_Pa"] = r.sigma_f_M_Pa;
    j["peak_force_N"] = r.peak_force_N;
    j["strain_at_peak"] = r.strain_at_peak;
  }
  return j;
}

json schedule_json(const dem::ScheduleResult& r) {
  return {{"type", "schedule"},
          {"T_start_K", r.T_start_K},
          {"T_end_K", r.T_end_K},
          {"T_min_K", r.T_min_K},
          {"T_max_K", r.T_max_K},
          {"master_time_s", r.master_time_s},
          {"advances", r.advances},
          {"iterations", r.iterations},
          {"broken_bonds", r.broken_bonds},
          {"strain_end", {{"x", r.strain_end[0]}, {"y", r.strain_end[1]}, {"z", r.strain_end[2]}}}};
}

json sample_json(const dem::Scenario& sc, const dem::Engine& engine, const dem::SampleStats& stats,
                 const std::optional<dem::InclusionReport>& inclusions, const std::optional<dem::NotchReport>& notch) {
  json s;
  s["name"] = sc.name;
  s["seed"] = sc.seed;
  s["elements"] = engine.elements().size();
  s["bonds"] = engine.bonds().size();
  s["coordination"] = stats.coordination;
  s["solid_fraction"] = stats.solid_fraction;
  s["fabric_eigenvalues"] = stats.fabric_eigenvalues;
  if (inclusions) {  // sample.inclusions (paper section 6)
    s["volume_fraction"] = inclusions->geometric_fraction;
    s["volume_fraction_target"] = inclusions->target_fraction;
    s["volume_fraction_elements"] = inclusions->element_fraction;
    s["inclusions"] = inclusions->inclusions.size();
    s["elements_per_inclusion"] = inclusions->elements_per_inclusion;
    s["inclusion_elements"] = inclusions->inclusion_elements;
  }
  if (notch)  // sample.notch: the cut bonds, apart from broken_bonds and crack_area_density
    s["notch"] = {{"precut_bonds", notch->cut_bonds},
                  {"precut_facet_area_m2", notch->cut_facet_area_m2},
                  {"precut_crack_area_density_per_m", notch->area_density_per_m()},
                  {"nominal_area_m2", notch->nominal_area_m2}};
  return s;
}

nlohmann::json fabric_json(const dem::SampleFabric& f) {
  return {{"fabric_eigenvalues", f.all.eigenvalues},
          {"fabric_spread", f.all.eigenvalue_spread},
          {"fabric_deviatoric_norm", f.all.deviatoric_norm},
          {"interior_elements", f.interior_elements},
          {"interior_coordination", f.interior_coordination},
          {"interior_solid_fraction", f.interior_solid_fraction},
          {"interior_bonds", f.interior.bonds},
          {"interior_fabric_eigenvalues", f.interior.eigenvalues},
          {"interior_fabric_spread", f.interior.eigenvalue_spread},
          {"interior_fabric_deviatoric_norm", f.interior.deviatoric_norm}};
}

}  // namespace thermodem
