#include "virtual_tests/virtual_tests.hpp"

#include <cmath>
#include <stdexcept>

namespace dem {
namespace {

void notify(const StageObserver& observe, const char* stage) {
  if (observe) observe(stage);
}

// Force a bond would carry with its thermal elongation fully blocked, averaged over bonds.
double blocked_thermal_force(const Engine& engine, double dT) {
  const BondStore& b = engine.bonds();
  double s = 0;
  for (std::size_t k = 0; k < b.size(); ++k) s += b.k_axial[k] * b.l0[k] * std::fabs(b.alpha[k] * dT);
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
  const auto ramp = static_cast<std::size_t>(std::ceil(std::fabs(stage.delta_T_K) / stage.dT_per_iteration_K));
  const std::uint64_t first = engine.iteration();
  for (std::size_t k = 1; k <= ramp; ++k) {
    // Temperature of iteration k computed from k, so no rounding accumulates along the ramp.
    const double done = std::min(1.0, static_cast<double>(k) * stage.dT_per_iteration_K / std::fabs(stage.delta_T_K));
    engine.set_temperature(k == ramp ? r.T_end_K : r.T_start_K + done * stage.delta_T_K);
    engine.iterate();
    notify(observe, "dilatometry");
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
  return r;
}

Vec3 strain_from(const BoxProbe& p, const Vec3& reference_length) {
  return (p.length - reference_length).cwiseQuotient(reference_length);
}

TensileResult run_tensile(Engine& engine, const TensileStage& stage, const StageObserver& observe) {
  if (!(stage.displacement_per_iteration_m > 0) || !(stage.max_strain > 0))
    throw std::invalid_argument("tensile: displacement_per_iteration_m and max_strain must be > 0");
  const Vec3 L_ref = probe_box(engine).length;
  const double v = stage.displacement_per_iteration_m / engine.time_step();
  engine.impose_face_velocity(Face::x_minus, 0, -v);
  engine.impose_face_velocity(Face::x_plus, 0, v);
  const std::uint64_t first = engine.iteration();
  // Least-squares sums for sigma = E eps + c over the loading.
  double n = 0, se = 0, ss = 0, see = 0, ses = 0;
  // Bound on the loading iterations: the faces alone would reach max_strain in half of it.
  const double needed = stage.max_strain * L_ref.x() / (2.0 * stage.displacement_per_iteration_m);
  const auto cap = static_cast<std::size_t>(std::ceil(4.0 * needed)) + 100;
  Vec3 eps = Vec3::Zero();
  BoxProbe p = probe_box(engine);
  for (std::size_t k = 0; k < cap && eps.x() < stage.max_strain; ++k) {
    engine.iterate();
    p = probe_box(engine);
    eps = strain_from(p, L_ref);
    n += 1;
    se += eps.x();
    ss += p.stress.x();
    see += eps.x() * eps.x();
    ses += eps.x() * p.stress.x();
    notify(observe, "tensile");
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
  TensileResult r;
  r.strain_xx = eps.x();
  r.strain_yy = eps.y();
  r.strain_zz = eps.z();
  r.stress_xx_Pa = p.stress.x();
  r.E_M_Pa = p.stress.x() / eps.x();
  r.nu_My = -eps.y() / eps.x();
  r.nu_Mz = -eps.z() / eps.x();
  r.nu_M = 0.5 * (r.nu_My + r.nu_Mz);
  const double det = n * see - se * se;
  r.E_M_fit_Pa = det > 0 ? (n * ses - se * ss) / det : 0.0;
  r.iterations = engine.iteration() - first;
  return r;
}

void run_relax(Engine& engine, const RelaxStage& stage, const StageObserver& observe) {
  for (std::size_t k = 0; k < stage.iterations; ++k) {
    engine.iterate();
    notify(observe, "relax");
  }
}

}  // namespace dem
