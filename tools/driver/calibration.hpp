// Calibration of micro parameters to macro targets (paper sections 4.4 and 5.3): R_mu for
// nu_M, then E_mu for E_M, then sigma_mu_f for sigma_M_f, on virtual tensile tests.
#pragma once

#include "thermodem/core/material.hpp"
#include "thermodem/core/sample_geometry.hpp"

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
  int threads = 0;
};

// Macro response of one material on one sample (E_M, nu_M from a frozen test; sigma_M_f
// from a destructive one when the material has a finite sigma_f_mu).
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

// Elastic (and, when want_failure, failure) response averaged over the seeds.
MacroResponse mean_response(SampleCache& cache, const dem::Material& m, std::size_t elements,
                            const CalibrationSettings& s, bool want_failure,
                            std::vector<MacroResponse>* each = nullptr);

// The paper's procedure; returns the calibrated material (name, alpha, density kept from `start`).
dem::Material calibrate(SampleCache& cache, const dem::Material& start, const CalibrationTargets& t,
                        const CalibrationSettings& s, const CalibrationLog& log);

}  // namespace thermodem
