// The scatter of the element stresses of a sample under a uniform equibiaxial stress, the state
// under a quenched face (docs/thermal.md, "Crack onset against Hasselman"); not run by CI.
//
//   shock_scatter SCENARIO [KEY=VALUE ...]
//
// For each axis a, the scenario's engine (at its bonding temperature, breaking off) with the
// faces across the two other axes held as rollers is cooled uniformly by 100 K and brought to
// its static equilibrium: the elements near the two free faces normal to a carry, on average,
// the in-plane stress sigma = E alpha dT / (1 - nu) and the hydrostatic stress 2 sigma / 3 that
// the failure criterion (eq. 14) reads. Over the three axes' surface elements (the engine's face
// sets) and skins (centres within one element spacing (V / N)^(1/3) of the face), it prints the
// mean in-plane stress, E / (1 - nu), the mean and largest element hydrostatic stress, their
// ratio and the ratio's 99th and 90th percentiles.
//
// Then the scenario's first thermal stage (a quench) on the same engine with breaking off and
// no explicit iterations, the mechanics brought to its static equilibrium after every thermal
// step: the elastic response to the field, linear in the quench's dT. Over time it prints the
// peaks of the largest element hydrostatic stress over sigma_f_mu (so the first break of the
// real quench, whose state is this one until then, comes at dT_c = dT / that peak) and of the
// surface elements' mean hydrostatic stress (over all six face sets, and over the face sets'
// central quarters, where a face is a plate), with their times.
#include "thermodem/virtual_tests/thermal_stage.hpp"
#include "thermodem/scenario/scenario.hpp"
#include "thermodem/static/static_solver.hpp"
#include "thermodem/setup/stepper_factory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

namespace {

struct Population {
  std::vector<double> hydrostatic;  // per element [Pa]
  double in_plane_sum = 0;          // sum of (sigma_bb + sigma_cc) / 2 [Pa]
};

void print(const char* name, Population p, double alpha_dT) {
  std::sort(p.hydrostatic.begin(), p.hydrostatic.end());
  const std::size_t n = p.hydrostatic.size();
  double mean = 0;
  for (double s : p.hydrostatic) mean += s / static_cast<double>(n);
  const double in_plane = p.in_plane_sum / static_cast<double>(n);
  const auto quantile = [&](double q) { return p.hydrostatic[static_cast<std::size_t>(q * static_cast<double>(n - 1))]; };
  std::printf("%-8s %6zu elements: in-plane %.4g MPa (E/(1-nu) %.4g GPa), hydrostatic mean %.4g MPa (%.4f of 2/3 "
              "in-plane), max %.4g MPa; max/mean %.4f, q99/mean %.4f, q90/mean %.4f, min/mean %.4f\n",
              name, n, in_plane / 1e6, in_plane / alpha_dT / 1e9, mean / 1e6, mean / (2.0 * in_plane / 3.0),
              p.hydrostatic.back() / 1e6, p.hydrostatic.back() / mean, quantile(0.99) / mean, quantile(0.90) / mean,
              p.hydrostatic.front() / mean);
}

// The linear quench's peaks (see the top of the file).
void quench(const dem::Engine& bonded, const dem::Scenario& scenario) {
  const dem::ThermalStage* found = nullptr;
  for (const dem::Stage& st : scenario.stages)
    if (!found) found = std::get_if<dem::ThermalStage>(&st);
  if (!found) return;
  dem::ThermalStage stage = *found;
  stage.mechanics = dem::StageSolver::explicit_dynamics;
  stage.iterations_per_step = 0;
  stage.frozen = true;
  dem::Engine e = bonded;
  e.set_breaking(false);
  dem::ThermalRun run(e, stage);
  const dem::StaticSolver solver(e);
  const std::size_t N = e.elements().size();
  const dem::Vec3 lo = e.box_min(), hi = e.box_max(), side = hi - lo;
  std::vector<std::uint8_t> surface(N, 0), central(N, 0);
  for (int f = 0; f < dem::kFaceCount; ++f)
    for (dem::Index i : e.faces()[f]) {
      surface[i] = 1;
      const dem::Vec3 u = (e.elements().reference_position.get(i) - lo).cwiseQuotient(side);
      bool inside = true;
      for (int b = 0; b < 3; ++b)
        if (b != f / 2 && std::fabs(u[b] - 0.5) > 0.25) inside = false;
      if (inside) central[i] = 1;
    }
  const double sigma_f = bonded.materials()[0].sigma_f_mu_Pa;
  double peak_ratio = 0, t_ratio = 0, peak_surface = 0, t_surface = 0, peak_central = 0, t_central = 0;
  while (!run.done()) {
    run.step();
    solver.equilibrate(e);
    double ratio = 0, sum_s = 0, sum_c = 0;
    std::size_t n_s = 0, n_c = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double h = e.element_stress(static_cast<dem::Index>(i)).trace() / 3.0;
      ratio = std::max(ratio, h / sigma_f);
      if (surface[i]) sum_s += h, ++n_s;
      if (central[i]) sum_c += h, ++n_c;
    }
    const double t = run.time();
    if (ratio > peak_ratio) peak_ratio = ratio, t_ratio = t;
    if (sum_s / n_s > peak_surface) peak_surface = sum_s / n_s, t_surface = t;
    if (sum_c / n_c > peak_central) peak_central = sum_c / n_c, t_central = t;
  }
  const double dT = bonded.reference_temperature() - stage.faces[0].value.at(0.0);
  std::printf("quench by %.2f K: largest element hydrostatic / sigma_f_mu peaks at %.4f (t = %.4g s): first break at "
              "dT_c = %.2f K\n", dT, peak_ratio, t_ratio, dT / peak_ratio);
  std::printf("  surface elements' mean hydrostatic peaks at %.4g MPa (t = %.4g s), the central quarters' at %.4g MPa "
              "(t = %.4g s): per K of dT %.5g and %.5g MPa\n", peak_surface / 1e6, t_surface, peak_central / 1e6,
              t_central, peak_surface / dT / 1e6, peak_central / dT / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: shock_scatter SCENARIO [KEY=VALUE ...]\n");
    return 2;
  }
  const std::vector<std::string> overrides(argv + 2, argv + argc);
  const dem::Scenario scenario = dem::read_scenario(argv[1], overrides);
  const dem::Engine bonded = dem::engine_from_scenario(scenario, 1).engine;
  const double dT = 100, alpha_dT = bonded.materials()[0].alpha_mu_per_K * dT;
  const std::size_t N = bonded.elements().size();
  const dem::Vec3 lo = bonded.box_min(), hi = bonded.box_max();
  const double spacing = std::cbrt((hi - lo).prod() / static_cast<double>(N));
  Population surface, skin;
  for (int a = 0; a < 3; ++a) {
    dem::Engine e = bonded;
    e.set_breaking(false);
    for (int f = 0; f < dem::kFaceCount; ++f)
      if (f / 2 != a) e.impose_face_velocity(static_cast<dem::Face>(f), f / 2, 0.0);
    e.set_temperature(e.reference_temperature() - dT);
    dem::StaticSolver(e).equilibrate(e);
    std::vector<std::uint8_t> on_face(N, 0);
    for (int f : {2 * a, 2 * a + 1})
      for (dem::Index i : e.faces()[f]) on_face[i] = 1;
    for (std::size_t i = 0; i < N; ++i) {
      const dem::Mat3 s = e.element_stress(static_cast<dem::Index>(i));
      const double x = e.elements().reference_position.get(i)[a];
      const double hydro = s.trace() / 3.0, in_plane = (s.trace() - s(a, a)) / 2.0;  // tension > 0
      if (on_face[i]) {
        surface.hydrostatic.push_back(hydro);
        surface.in_plane_sum += in_plane;
      }
      if (std::min(x - lo[a], hi[a] - x) < spacing) {
        skin.hydrostatic.push_back(hydro);
        skin.in_plane_sum += in_plane;
      }
    }
  }
  std::printf("%zu elements, element spacing (V/N)^(1/3) %.4g m, uniform cooling %.0f K under rollers\n", N, spacing, dT);
  print("surface", surface, alpha_dT);
  print("skin", skin, alpha_dT);
  quench(bonded, scenario);
  return 0;
}
