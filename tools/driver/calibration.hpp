// Calibration of micro parameters to macro targets (paper sections 4.4 and 5.3): R_mu for
// nu_M, then E_mu for E_M, then sigma_mu_f for sigma_M_f, on virtual tensile tests.
#pragma once

#include "thermodem/core/material.hpp"
#include "thermodem/core/sample_geometry.hpp"
#include "thermodem/failure/failure_rule.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace thermodem {

struct CalibrationTargets {
  double E_M_Pa = 72e9;
  double nu_M = 0.23;
  double sigma_f_M_Pa = 50e6;
};

struct CalibrationSettings {
  std::vector<std::size_t> search_elements{2000, 10000};  // R_mu search on the first, refined on the last
  std::vector<std::uint64_t> seeds{1, 2, 3, 4};
  double box_side_m = 2.2e-3;          // one cube refined (paper Figure 12)
  double elastic_strain = 1e-4;        // frozen tensile test for E_M and nu_M
  double elastic_rate_m = 2e-11;       // face displacement per iteration
  double failure_rate_m = 1e-10;       // destructive tensile test for sigma_M_f
  double nu_tolerance = 0.002;
  double sigma_tolerance = 0.01;       // relative
  // The failure rule of the destructive tests, so the rule sigma_f_mu is calibrated for (the
  // frozen tests do not break: E_M and nu_M do not depend on it). softening needs the
  // material's fracture_energy_J_per_m2.
  dem::FailureRule failure_rule = dem::FailureRule::paper;
  int threads = 0;
};

// Macro response of one material on one sample (E_M, nu_M from a frozen test; sigma_M_f
// from a destructive one); 0 for a test not run.
struct MacroResponse {
  std::size_t elements = 0;
  std::uint64_t seed = 0;
  double E_M_Pa = 0, nu_M = 0, sigma_f_M_Pa = 0;
};

// Samples packed once per (elements, seed) and reused.
class SampleCache {
 public:
  explicit SampleCache(double box_side_m) : side_(box_side_m) {}
  const dem::SampleGeometry& get(std::size_t elements, std::uint64_t seed);

 private:
  double side_;
  std::map<std::pair<std::size_t, std::uint64_t>, dem::SampleGeometry> samples_;
};

using CalibrationLog = std::function<void(const std::string&)>;

// Which virtual tests a response runs: the frozen one (E_M, nu_M), the destructive one
// (sigma_M_f, under s.failure_rule), or both.
enum class Tests { elastic, strength, both };

// The response to `tests` averaged over the seeds; `each` gets one row per seed.
MacroResponse mean_response(SampleCache& cache, const dem::Material& m, std::size_t elements,
                            const CalibrationSettings& s, Tests tests,
                            std::vector<MacroResponse>* each = nullptr);

// The paper's procedure; returns the calibrated material (name, alpha, density and the other
// values kept from `start`). `strength_rows`: as calibrate_strength's.
dem::Material calibrate(SampleCache& cache, const dem::Material& start, const CalibrationTargets& t,
                        const CalibrationSettings& s, const CalibrationLog& log,
                        std::vector<MacroResponse>* strength_rows = nullptr);

// Its last step alone: sigma_f_mu for sigma_M_f (under s.failure_rule), E_mu and R_mu kept
// from `m`, starting from m.sigma_f_mu_Pa (finite, > 0), on s.search_elements.back(). Scales
// sigma_f_mu by target / response until the mean over the seeds is within s.sigma_tolerance
// (at most 5 scalings; then throws std::runtime_error). `strength_rows` gets the per-seed
// destructive tests of the returned material (elements, seed, sigma_f_M_Pa; E_M and nu_M 0).
dem::Material calibrate_strength(SampleCache& cache, dem::Material m, const CalibrationTargets& t,
                                 const CalibrationSettings& s, const CalibrationLog& log,
                                 std::vector<MacroResponse>* strength_rows = nullptr);

}  // namespace thermodem
