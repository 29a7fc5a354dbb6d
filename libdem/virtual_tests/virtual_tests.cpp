#include "virtual_tests/virtual_tests.hpp"

#include "bonds/bond_loop.hpp"
#include "core/temperature_ramp.hpp"

#include <cmath>
#include <stdexcept>

namespace dem {
namespace {

// Least-squares slopes of three series y (a vector) against one x.
struct LinearFit {
  std::size_t n = 0;
  double sx = 0, sxx = 0;
  Vec3 sy = Vec3::Zero(), sxy = Vec3::Zero();
  void add(double x, const Vec3& y) {
    ++n;
    sx += x;
    sxx += x * x;
    sy += y;
    sxy += x * y;
  }
  Vec3 slope() const {
    const double det = static_cast<double>(n) * sxx - sx * sx;
    return det > 0 ? Vec3((static_cast<double>(n) * sxy - sx * sy) / det) : Vec3::Zero();
  }
};

void notify(const StageObserver& observe, const char* stage) {
  if (observe) observe(stage);
}

// Force a bond would carry with its thermal elongation fully blocked, averaged over bonds.
double blocked_thermal_force(const Engine& engine, double dT) {
  const BondStore& b = engine.bonds();
  double s = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const BondConstants c = bond_constants(engine.elements(), b, k);
    s += c.k_axial * c.l0 * std::fabs(c.alpha * dT);
  }
  return b.size() ? s / static_cast<double>(b.size()) : 0.0;
}

}  // namespace

DilatometryResult run_dilatometry(Engine& engine, const DilatometryStage& stage,
                                  const StageObserver& observe) {
  if (stage.delta_T_K == 0 || !(stage.dT_per_iteration_K > 0))
    throw std::invalid_argument("dilatometry: delta_T_K must be non-zero and dT_per_iteration_K > 0");
  DilatometryResult r;
  r.T_start_K = engine.temperature();
  r.T_end_K = r.T_start_K + stage.delta_T_K;
  r.length_start = probe_box(engine).length;
  r.broken_start = engine.broken_bonds();
  std::vector<LinearFit> fits(stage.fits.size());
  const std::uint64_t first = engine.iteration();
  for (std::uint64_t k = 1;; ++k) {
    // The Stepper's ramp (core/temperature_ramp.hpp): the same temperatures however it is cut.
    const RampIncrement step = ramp_increment(r.T_start_K, r.T_end_K, stage.dT_per_iteration_K, k);
    engine.set_temperature(step.T_K);
    engine.iterate();
    if (r.first_break_T_K == 0 && engine.broken_bonds() > r.broken_start) r.first_break_T_K = engine.temperature();
    if (!fits.empty()) {
      const double T = engine.temperature();
      const Vec3 eps = (probe_box(engine).length - r.length_start).cwiseQuotient(r.length_start);
      for (std::size_t f = 0; f < fits.size(); ++f) {
        const AlphaFit& range = stage.fits[f];
        if (T >= std::min(range.from_K, range.to_K) && T <= std::max(range.from_K, range.to_K))
          fits[f].add(T, eps);
      }
    }
    notify(observe, "dilatometry");
    if (step.last) break;
  }
  for (std::size_t k = 0; k < stage.relax_iterations; ++k) {
    engine.iterate();
    notify(observe, "dilatometry_relax");
  }
  r.length_end = probe_box(engine).length;
  const double dT = r.T_end_K - r.T_start_K;
  r.alpha_M = (r.length_end - r.length_start).cwiseQuotient(r.length_start) / dT;
  const double scale = blocked_thermal_force(engine, engine.temperature() - engine.reference_temperature());
  r.residual_force_ratio = scale > 0 ? max_element_force(engine) / scale : 0.0;
  r.iterations = engine.iteration() - first;
  r.broken_end = engine.broken_bonds();
  r.hydrostatic_matrix_Pa = mean_hydrostatic_stress(engine, Phase::matrix);
  r.hydrostatic_inclusion_Pa = mean_hydrostatic_stress(engine, Phase::inclusion);
  r.hydrostatic_inclusion_core_Pa = mean_core_hydrostatic_stress(engine, Phase::inclusion);
  for (std::size_t f = 0; f < fits.size(); ++f)
    r.fits.push_back({stage.fits[f], fits[f].slope(), fits[f].n});
  return r;
}

Vec3 strain_from(const BoxProbe& p, const Vec3& reference_length) {
  return (p.length - reference_length).cwiseQuotient(reference_length);
}

TensileResult run_tensile(Engine& engine, const TensileStage& stage, const StageObserver& observe) {
  if (!(stage.displacement_per_iteration_m > 0) || !(stage.max_strain > 0))
    throw std::invalid_argument("tensile: displacement_per_iteration_m and max_strain must be > 0");
  const bool breaking_before = engine.breaking();
  if (stage.frozen) engine.set_breaking(false);
  const std::size_t broken_before = engine.broken_bonds();
  const Vec3 L_ref = probe_box(engine).length;
  const double v = stage.displacement_per_iteration_m / engine.time_step();
  engine.impose_face_velocity(Face::x_minus, 0, -v);
  engine.impose_face_velocity(Face::x_plus, 0, v);
  const std::uint64_t first = engine.iteration();
  TensileResult r;
  LinearFit fit;  // sigma_xx against eps_xx over the loading up to the peak
  // Bound on the loading iterations: the faces alone would reach max_strain in half of it.
  const double needed = stage.max_strain * L_ref.x() / (2.0 * stage.displacement_per_iteration_m);
  const auto cap = static_cast<std::size_t>(std::ceil(4.0 * needed)) + 100;
  Vec3 eps = Vec3::Zero(), eps_peak = Vec3::Zero();
  BoxProbe p = probe_box(engine);
  double peak = 0;
  for (std::size_t k = 0; k < cap && eps.x() < stage.max_strain; ++k) {
    engine.iterate();
    p = probe_box(engine);
    eps = strain_from(p, L_ref);
    if (p.stress.x() > peak) {
      peak = p.stress.x();
      eps_peak = eps;
    }
    if (!r.failed) fit.add(eps.x(), Vec3::Constant(p.stress.x()));
    // Figure 10c: a sudden drop of sigma_xx below (1 - failure_drop) of its peak.
    if (!r.failed && engine.broken_bonds() > broken_before && p.stress.x() < (1.0 - stage.failure_drop) * peak) {
      r.failed = true;
      r.sigma_f_M_Pa = peak;
      r.strain_at_peak = eps_peak.x();
    }
    notify(observe, "tensile");
    if (r.failed && stage.stop_at_failure) break;
  }
  engine.impose_face_velocity(Face::x_minus, 0, 0.0);
  engine.impose_face_velocity(Face::x_plus, 0, 0.0);
  for (std::size_t k = 0; k < stage.hold_iterations; ++k) {
    engine.iterate();
    notify(observe, "tensile_hold");
  }
  p = probe_box(engine);
  eps = strain_from(p, L_ref);
  engine.release_constraints();
  engine.set_breaking(breaking_before);
  // Moduli from the elastic part: the end of loading, or the peak for a failed sample.
  const Vec3 e = r.failed ? eps_peak : eps;
  const double sigma = r.failed ? peak : p.stress.x();
  r.strain_xx = eps.x();
  r.strain_yy = eps.y();
  r.strain_zz = eps.z();
  r.stress_xx_Pa = p.stress.x();
  r.E_M_Pa = sigma / e.x();
  r.nu_My = -e.y() / e.x();
  r.nu_Mz = -e.z() / e.x();
  r.nu_M = 0.5 * (r.nu_My + r.nu_Mz);
  r.E_M_fit_Pa = fit.slope().x();
  r.iterations = engine.iteration() - first;
  r.broken_bonds = engine.broken_bonds() - broken_before;
  return r;
}

void run_relax(Engine& engine, const RelaxStage& stage, const StageObserver& observe) {
  for (std::size_t k = 0; k < stage.iterations; ++k) {
    engine.iterate();
    notify(observe, "relax");
  }
}

}  // namespace dem
