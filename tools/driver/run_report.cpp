#include "driver/run_report.hpp"

#include "driver/atomic_file.hpp"

#include <algorithm>
#include <cstdio>

namespace thermodem {

using nlohmann::json;

// The analytic references of section 2-3 for the scenario's reference phases: Hashin-Shtrikman
// bounds at the achieved inclusion fraction and Selsing's pressure for the cooling the stages
// do below their start (none when they do not cool below it).
void add_references(const dem::Scenario& sc, double fraction, double T_start_K, json& summary) {
  if (!sc.reference) return;
  const dem::HashinShtrikman hs = dem::hashin_shtrikman(sc.reference->matrix, sc.reference->inclusion, fraction);
  summary["E_lower_Pa"] = hs.E_lower_Pa;
  summary["E_upper_Pa"] = hs.E_upper_Pa;
  summary["alpha_lower_per_K"] = hs.alpha_lower_per_K;
  summary["alpha_upper_per_K"] = hs.alpha_upper_per_K;
  double T = T_start_K, T_min = T;
  for (const dem::Stage& st : sc.stages)
    if (const auto* d = std::get_if<dem::DilatometryStage>(&st)) T_min = std::min(T_min, T += d->delta_T_K);
    else if (const auto* sch = std::get_if<dem::ScheduleStage>(&st))
      for (const dem::SchedulePoint& p : sch->points) T_min = std::min(T_min, T = p.T_K);
  if (!(T_min < T_start_K)) return;
  summary["selsing_cooling_K"] = T_start_K - T_min;
  summary["selsing_pressure_Pa"] = dem::selsing_pressure(sc.reference->matrix, sc.reference->inclusion, T_start_K - T_min);
}

// One line per measured macro value beside its Hashin-Shtrikman bounds.
void print_references(const json& s) {
  if (!s.contains("E_lower_Pa")) return;
  if (s.contains("E_M_Pa"))
    std::printf("E_M = %.2f GPa; Hashin-Shtrikman bounds [%.2f, %.2f] GPa\n", s["E_M_Pa"].get<double>() / 1e9,
                s["E_lower_Pa"].get<double>() / 1e9, s["E_upper_Pa"].get<double>() / 1e9);
  if (s.contains("alpha_M_per_K"))
    std::printf("alpha_M = %.4e 1/K; Hashin-Shtrikman (Levin) bounds [%.4e, %.4e] 1/K\n",
                s["alpha_M_per_K"]["mean"].get<double>(), s["alpha_lower_per_K"].get<double>(),
                s["alpha_upper_per_K"].get<double>());
  std::printf("broken bonds %llu of %llu (damage %.4f, crack surface S_c = %.4g 1/m)",
              s["broken_bonds"].get<unsigned long long>(), s["bonds"].get<unsigned long long>(),
              s["damage"].get<double>(), s["crack_area_density_per_m"].get<double>());
  if (s.value("softening_bonds", 0) > 0)
    std::printf("; %llu bonds softening, dissipated crack surface S_G = %.4g 1/m",
                s["softening_bonds"].get<unsigned long long>(), s["dissipated_crack_area_density_per_m"].get<double>());
  if (s.contains("selsing_pressure_Pa"))
    std::printf("; Selsing pressure for the %.1f K cooling %.2f MPa", s["selsing_cooling_K"].get<double>(),
                s["selsing_pressure_Pa"].get<double>() / 1e6);
  std::printf("\n");
}

// breaks.csv: every bond break, in the order they happened.
void write_breaks(const dem::Engine& engine, const std::filesystem::path& file) {
  AtomicFile out(file);
  out.stream() << "iteration,T [K],element,bond,x [m],y [m],z [m],hydrostatic_stress [Pa]\n";
  for (const dem::BreakEvent& b : engine.break_log())
    out.stream() << b.iteration << ',' << b.temperature_K << ',' << b.element << ',' << b.bond << ','
                 << b.position.x() << ',' << b.position.y() << ',' << b.position.z() << ','
                 << b.hydrostatic_Pa << '\n';
  out.commit();
}

// Folds one stage's results into the summary's top-level keys (the last stage of a kind wins).
void summarise_stage(const json& r, json& summary) {
  if (r["type"] == "dilatometry") {
    summary["alpha_M_per_K"] = r["alpha_M_per_K"];
    for (const json& f : r["fits"]) summary[f["key"].get<std::string>()] = f["alpha_M_per_K"];
    summary["inclusion_hydrostatic_stress_Pa"] = r["hydrostatic_stress_Pa"]["inclusion"];
    summary["matrix_hydrostatic_stress_Pa"] = r["hydrostatic_stress_Pa"]["matrix"];
    summary["inclusion_core_hydrostatic_stress_Pa"] = r["hydrostatic_stress_Pa"]["inclusion_core"];
  }
  if (r["type"] == "tensile") {
    summary["E_M_Pa"] = r["E_M_Pa"];
    summary["nu_M"] = r["nu_M"];
    if (r.contains("sigma_f_M_Pa")) summary["sigma_f_M_Pa"] = r["sigma_f_M_Pa"];
  }
  if (r["type"] == "thermal")
    for (const char* key : {"volume_m3", "outer_face_area_m2", "heat_capacity_J_per_K"}) summary[key] = r[key];
}

// One or two lines for a finished stage with its measured values.
void print_stage_result(const json& r, const json& timing) {
  {
    if (r["type"] == "dilatometry")
      std::printf("dilatometry %+.1f K: alpha_M = (%.5e, %.5e, %.5e) 1/K, residual force ratio %.2e\n",
                  r["T_end_K"].get<double>() - r["T_start_K"].get<double>(),
                  r["alpha_M_per_K"]["x"].get<double>(), r["alpha_M_per_K"]["y"].get<double>(),
                  r["alpha_M_per_K"]["z"].get<double>(), r["residual_force_ratio"].get<double>());
    if (r["type"] == "dilatometry")
      for (const json& f : r["fits"])
        std::printf("  %s: regression %.1f -> %.1f K: alpha_M = %.5e 1/K (x %.5e, y %.5e, z %.5e)\n",
                    f["key"].get<std::string>().c_str(), f["from_K"].get<double>(), f["to_K"].get<double>(),
                    f["alpha_M_per_K"]["mean"].get<double>(), f["alpha_M_per_K"]["x"].get<double>(),
                    f["alpha_M_per_K"]["y"].get<double>(), f["alpha_M_per_K"]["z"].get<double>());
    if (r["type"] == "dilatometry" && r["broken_bonds"].get<std::size_t>() > 0)
      std::printf("  %zu bonds broke, the first at T = %.2f K; crack surface S_c = %.4g 1/m\n",
                  r["broken_bonds"].get<std::size_t>(), r["first_break_T_K"].get<double>(),
                  r["crack_area_density_per_m"].get<double>());
    if (r["type"] == "tensile")
      std::printf("tensile%s to eps_xx = %.3e: E_M = %.4g GPa (fit %.4g GPa), nu_M = %.4f (y %.4f, z %.4f)\n",
                  r["frozen"].get<bool>() ? " (frozen)" : "", r["strain_xx"].get<double>(),
                  r["E_M_Pa"].get<double>() / 1e9, r["E_M_fit_Pa"].get<double>() / 1e9, r["nu_M"].get<double>(),
                  r["nu_M_y"].get<double>(), r["nu_M_z"].get<double>());
    if (r["type"] == "schedule")
      std::printf("schedule to t = %.6g s: T %.2f -> %.2f K (range %.2f .. %.2f K), %llu advances, %llu iterations, "
                  "%llu bonds broke (S_c = %.4g 1/m), eps_xx = %.4e\n",
                  r["master_time_s"].get<double>(), r["T_start_K"].get<double>(), r["T_end_K"].get<double>(),
                  r["T_min_K"].get<double>(), r["T_max_K"].get<double>(), r["advances"].get<unsigned long long>(),
                  r["iterations"].get<unsigned long long>(), r["broken_bonds"].get<unsigned long long>(),
                  r["crack_area_density_per_m"].get<double>(), r["strain_end"]["x"].get<double>());
    if (r["type"] == "thermal")
      std::printf("thermal for %.6g s (%llu steps of %.4g s): T %.2f -> %.2f K (range %.2f .. %.2f K), %llu iterations, "
                  "%llu bonds broke\n",
                  r["duration_s"].get<double>(), r["steps"].get<unsigned long long>(), r["time_step_s"].get<double>(),
                  r["T_start_K"].get<double>(), r["T_end_K"].get<double>(), r["T_min_K"].get<double>(),
                  r["T_max_K"].get<double>(), r["iterations"].get<unsigned long long>(),
                  r["broken_bonds"].get<unsigned long long>());
    if (r["type"] == "relax") std::printf("relax: %llu iterations\n", r["iterations"].get<unsigned long long>());
    if (r["type"] == "tensile" && r["failed"].get<bool>())
      std::printf("  failure: sigma_f_M = %.4g MPa (peak load %.4g N) at eps_xx = %.3e, %zu bonds broken (S_c = %.4g 1/m)\n",
                  r["sigma_f_M_Pa"].get<double>() / 1e6, r.value("peak_force_N", 0.0), r["strain_at_peak"].get<double>(),
                  r["broken_bonds"].get<std::size_t>(), r["crack_area_density_per_m"].get<double>());
    if (!timing.is_null() && timing["checkpoints"].get<std::size_t>() > 0)
      std::printf("  %zu checkpoint%s (%.2f s writing, %.2f %% of the stage's %.1f s)\n",
                  timing["checkpoints"].get<std::size_t>(), timing["checkpoints"].get<std::size_t>() == 1 ? "" : "s",
                  timing["checkpoint_write_s"].get<double>(),
                  100.0 * timing["checkpoint_write_s"].get<double>() / std::max(timing["wall_s"].get<double>(), 1e-9),
                  timing["wall_s"].get<double>());
  }
}

}  // namespace thermodem
