#include "driver/calibration.hpp"

#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/engine/engine.hpp"
#include "thermodem/virtual_tests/virtual_tests.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace thermodem {
namespace {

dem::EngineSettings tensile_settings(const CalibrationSettings& s, dem::FailureRule rule) {
  dem::EngineSettings es;
  es.integrator.local_damping = 0.3;  // quasi-static loading (as the bundled scenarios)
  es.threads = s.threads;
  es.failure_rule = rule;
  return es;
}

// E_M, nu_M (frozen, small strain: nothing breaks, so under the paper's rule whatever the
// calibration's) and sigma_M_f (destructive, under s.failure_rule) on one sample.
MacroResponse response(const dem::SampleGeometry& g, const dem::Material& m, const CalibrationSettings& s,
                       Tests tests) {
  MacroResponse r;
  r.elements = g.size();
  r.seed = g.seed;
  if (tests != Tests::strength) {
    dem::Engine e(g, {m}, tensile_settings(s, dem::FailureRule::paper));
    dem::TensileStage st;
    st.displacement_per_iteration_m = s.elastic_rate_m;
    st.max_strain = s.elastic_strain;
    st.frozen = true;
    const dem::TensileResult t = dem::run_tensile(e, st);
    r.E_M_Pa = t.E_M_Pa;
    r.nu_M = t.nu_M;
  }
  if (tests != Tests::elastic) {
    dem::Engine e(g, {m}, tensile_settings(s, s.failure_rule));
    dem::TensileStage st;
    st.displacement_per_iteration_m = s.failure_rate_m;
    st.max_strain = 0.02;
    const dem::TensileResult t = dem::run_tensile(e, st);
    if (!t.failed)
      throw std::runtime_error("calibrate: no failure up to eps_xx = " + std::to_string(t.strain_xx) +
                               " with sigma_f_mu = " + std::to_string(m.sigma_f_mu_Pa) + " Pa");
    r.sigma_f_M_Pa = t.sigma_f_M_Pa;
  }
  return r;
}

std::string describe(const char* step, const dem::Material& m, const MacroResponse& r) {
  char line[256];
  std::snprintf(line, sizeof line, "%-8s N=%-6zu R_mu=%.5f E_mu=%.5g Pa -> E_M=%.4g GPa nu_M=%.4f", step,
                r.elements, m.R_mu, m.E_mu_Pa, r.E_M_Pa / 1e9, r.nu_M);
  return line;
}

std::string describe_strength(const dem::Material& m, const MacroResponse& r, dem::FailureRule rule) {
  char line[256];
  std::snprintf(line, sizeof line, "%-8s N=%-6zu rule=%s sigma_f_mu=%.9g Pa -> sigma_f_M=%.4f MPa", "sigma_f",
                r.elements, dem::kFailureRuleNames[static_cast<int>(rule)], m.sigma_f_mu_Pa, r.sigma_f_M_Pa / 1e6);
  return line;
}

}  // namespace

const dem::SampleGeometry& SampleCache::get(std::size_t elements, std::uint64_t seed) {
  const auto key = std::make_pair(elements, seed);
  auto it = samples_.find(key);
  if (it != samples_.end()) return it->second;
  dem::PackingSpec spec;
  spec.elements = elements;
  spec.box_side_m = side_;
  spec.seed = seed;
  return samples_.emplace(key, dem::build_sample(spec)).first->second;
}

MacroResponse mean_response(SampleCache& cache, const dem::Material& m, std::size_t elements,
                            const CalibrationSettings& s, Tests tests, std::vector<MacroResponse>* each) {
  MacroResponse mean;
  mean.elements = elements;
  for (std::uint64_t seed : s.seeds) {
    const MacroResponse r = response(cache.get(elements, seed), m, s, tests);
    if (each) each->push_back(r);
    mean.E_M_Pa += r.E_M_Pa / static_cast<double>(s.seeds.size());
    mean.nu_M += r.nu_M / static_cast<double>(s.seeds.size());
    mean.sigma_f_M_Pa += r.sigma_f_M_Pa / static_cast<double>(s.seeds.size());
  }
  return mean;
}

dem::Material calibrate(SampleCache& cache, const dem::Material& start, const CalibrationTargets& t,
                        const CalibrationSettings& s, const CalibrationLog& log,
                        std::vector<MacroResponse>* strength_rows) {
  if (s.search_elements.empty() || s.seeds.empty()) throw std::invalid_argument("calibrate: no sizes or seeds");
  dem::Material m = start;
  m.sigma_f_mu_Pa = std::numeric_limits<double>::infinity();
  // Step 1: R_mu to reach nu_M (nu_M falls as the beams thicken). Secant steps, on each
  // search size in turn, from the last two points; E_mu does not change nu_M.
  double r0 = m.R_mu, r1 = 0;
  double f0 = 0, f1 = 0;
  for (std::size_t n : s.search_elements) {
    m.R_mu = r0;
    const MacroResponse a = mean_response(cache, m, n, s, Tests::elastic);
    log(describe("R_mu", m, a));
    f0 = a.nu_M - t.nu_M;
    r1 = r0 * (f0 > 0 ? 1.15 : 0.87);
    for (int it = 0; it < 10 && std::fabs(f0) > s.nu_tolerance; ++it) {
      m.R_mu = r1;
      const MacroResponse b = mean_response(cache, m, n, s, Tests::elastic);
      log(describe("R_mu", m, b));
      f1 = b.nu_M - t.nu_M;
      const double next = f1 == f0 ? r1 : r1 - f1 * (r1 - r0) / (f1 - f0);
      r0 = r1;
      f0 = f1;
      r1 = std::clamp(next, 0.5 * r0, 2.0 * r0);  // keep the step sane
    }
    m.R_mu = r0;
  }
  // nu_M is bounded on a packing (it rises toward a limit as the beams thin): a target past it
  // is not reached, and a material that misses it is not a calibration.
  if (std::fabs(f0) > s.nu_tolerance) {
    std::ostringstream msg;
    msg << "calibrate: nu_M = " << t.nu_M + f0 << " at R_mu = " << m.R_mu << " after the R_mu search on "
        << s.search_elements.back() << " elements is " << std::fabs(f0) << " from the target " << t.nu_M
        << " (tolerance " << s.nu_tolerance << "): this packing does not reach it; no material written";
    throw std::runtime_error(msg.str());
  }
  // Step 2: E_mu to reach E_M. Every force scales with E_mu and the time step with
  // E_mu^-1/2, so in iterations the whole test is E_mu-invariant: E_M is exactly linear.
  const std::size_t n = s.search_elements.back();
  MacroResponse e = mean_response(cache, m, n, s, Tests::elastic);
  m.E_mu_Pa *= t.E_M_Pa / e.E_M_Pa;
  e = mean_response(cache, m, n, s, Tests::elastic);
  log(describe("E_mu", m, e));
  // Step 3: sigma_f_mu to reach sigma_M_f (calibrate_strength).
  m.sigma_f_mu_Pa = std::isfinite(start.sigma_f_mu_Pa) ? start.sigma_f_mu_Pa : t.sigma_f_M_Pa;
  return calibrate_strength(cache, m, t, s, log, strength_rows);
}

dem::Material calibrate_strength(SampleCache& cache, dem::Material m, const CalibrationTargets& t,
                                 const CalibrationSettings& s, const CalibrationLog& log,
                                 std::vector<MacroResponse>* strength_rows) {
  if (s.search_elements.empty() || s.seeds.empty()) throw std::invalid_argument("calibrate: no sizes or seeds");
  if (!(std::isfinite(m.sigma_f_mu_Pa) && m.sigma_f_mu_Pa > 0))
    throw std::invalid_argument("calibrate: the start of the sigma_f_mu search must be a finite number > 0 Pa");
  // sigma_f_mu to reach sigma_M_f: thresholds and loads scale together, so the response is
  // close to linear in sigma_f_mu; repeat the scaling until within tolerance.
  const std::size_t n = s.search_elements.back();
  double ratio = 0;
  for (int it = 0; it < 5; ++it) {
    std::vector<MacroResponse> rows;
    const MacroResponse f = mean_response(cache, m, n, s, Tests::strength, &rows);
    log(describe_strength(m, f, s.failure_rule));
    ratio = t.sigma_f_M_Pa / f.sigma_f_M_Pa;
    if (std::fabs(ratio - 1.0) <= s.sigma_tolerance) {
      if (strength_rows) *strength_rows = rows;
      return m;
    }
    m.sigma_f_mu_Pa *= ratio;
  }
  std::ostringstream msg;
  msg << "calibrate: sigma_M_f is still " << std::fabs(1.0 / ratio - 1.0) * 100 << " % from the target "
      << t.sigma_f_M_Pa << " Pa after 5 scalings of sigma_f_mu (tolerance " << s.sigma_tolerance * 100
      << " %); no material written";
  throw std::runtime_error(msg.str());
}

}  // namespace thermodem
