// `thermodem calibrate`: micro parameters for macro targets, the Figure 11 table, and a
// material file with its calibration record.
#include "cli/commands.hpp"
#include "cli/run_options.hpp"
#include "driver/atomic_file.hpp"
#include "driver/calibration.hpp"
#include "driver/run.hpp"
#include "thermodem/scenario/scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace thermodem {
namespace {

struct CalibrateArgs {
  std::string name = "glass";
  CalibrationTargets targets;
  dem::Material start;
  CalibrationSettings settings;
  std::vector<std::size_t> table_elements{2000, 10000, 20000};
  std::string out;
  std::string check;         // a material file: only its table, no search
  std::string elastic_from;  // a material file: its E_mu, R_mu kept, only sigma_f_mu searched
  double fracture_energy = 0;  // --fracture-energy [J/m^2]; 0: the material's
  std::string rule = dem::kFailureRuleNames[0];  // --failure-rule, into settings.failure_rule
};

const char* rule_name(dem::FailureRule r) { return dem::kFailureRuleNames[static_cast<int>(r)]; }

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

// The material file: the calibrated set, then the record of how it was obtained.
std::string material_yaml(const CalibrateArgs& a, const dem::Material& m, const std::vector<MacroResponse>& table) {
  std::ostringstream y;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  const char* rule = rule_name(a.settings.failure_rule);
  y << "# " << a.name << ": micro parameters from `thermodem calibrate` (" << date << ").\n";
  if (a.elastic_from.empty())
    y << "# Procedure (paper section 5.3): R_mu for nu_M, then E_mu for E_M (frozen tensile tests to\n"
      << "# eps_xx = " << number(a.settings.elastic_strain) << "), then sigma_f_mu for sigma_M_f (destructive tests,\n";
  else
    y << "# E_mu, R_mu (and the other values) of " << a.elastic_from << ", not searched; sigma_f_mu for\n"
      << "# sigma_M_f (the last step of paper section 5.3: destructive tests,\n";
  y << "# failure rule " << rule << "), averaged over seeds on samples of one " << number(a.settings.box_side_m)
    << " m cube.\n"
    << "# sigma_f_mu holds for `failure.rule: " << rule << "` (calibration.failure_rule).\n"
    << "material:\n"
    << "  name: " << a.name << "\n"
    << "  E_mu_Pa: " << number(m.E_mu_Pa) << "\n"
    << "  R_mu: " << number(m.R_mu) << "\n"
    << "  nu_mu: " << number(m.nu_mu) << "\n"
    << "  alpha_mu_per_K: " << number(m.alpha_mu_per_K) << "\n"
    << "  density_kg_per_m3: " << number(m.density_kg_per_m3) << "\n"
    << "  sigma_f_mu_Pa: " << number(m.sigma_f_mu_Pa) << "\n";
  if (m.conductivity_W_per_m_K > 0) y << "  conductivity_W_per_m_K: " << number(m.conductivity_W_per_m_K) << "\n";
  if (m.specific_heat_J_per_kg_K > 0) y << "  specific_heat_J_per_kg_K: " << number(m.specific_heat_J_per_kg_K) << "\n";
  if (m.fracture_energy_J_per_m2 > 0) y << "  fracture_energy_J_per_m2: " << number(m.fracture_energy_J_per_m2) << "\n";
  y << "calibration:\n"
    << "  failure_rule: " << rule << "\n"
    << "  targets: {E_M_Pa: " << number(a.targets.E_M_Pa) << ", nu_M: " << number(a.targets.nu_M)
    << ", sigma_f_M_Pa: " << number(a.targets.sigma_f_M_Pa) << "}\n";
  if (!a.elastic_from.empty()) y << "  elastic_from: " << a.elastic_from << "\n";
  y << "  search_elements: [";
  for (std::size_t k = 0; k < a.settings.search_elements.size(); ++k) y << (k ? ", " : "") << a.settings.search_elements[k];
  y << "]\n  seeds: [";
  for (std::size_t k = 0; k < a.settings.seeds.size(); ++k) y << (k ? ", " : "") << a.settings.seeds[k];
  y << "]\n  achieved:\n";
  for (const MacroResponse& r : table)
    y << "    - {elements: " << r.elements << ", seed: " << r.seed << ", E_M_Pa: " << number(r.E_M_Pa)
      << ", nu_M: " << number(r.nu_M) << ", sigma_f_M_Pa: " << number(r.sigma_f_M_Pa) << "}\n";
  return y.str();
}

void print_header() {
  std::printf("%8s %5s %10s %8s %15s\n", "elements", "seed", "E_M [GPa]", "nu_M", "sigma_M_f [MPa]");
}
void print_row(const MacroResponse& r) {
  std::printf("%8zu %5llu %10.3f %8.4f %15.3f\n", r.elements, static_cast<unsigned long long>(r.seed),
              r.E_M_Pa / 1e9, r.nu_M, r.sigma_f_M_Pa / 1e6);
  std::fflush(stdout);
}

// Per size: mean, sample standard deviation, and the mean's deviation from the targets.
void print_means(const std::vector<MacroResponse>& table, const CalibrationTargets& t) {
  std::map<std::size_t, std::vector<const MacroResponse*>> by_size;
  for (const MacroResponse& r : table) by_size[r.elements].push_back(&r);
  std::printf("%8s %10s %8s %15s   %s\n", "elements", "E_M [GPa]", "nu_M", "sigma_M_f [MPa]",
              "(sd; mean - target)");
  for (const auto& size_rows : by_size) {
    const std::size_t n = size_rows.first;
    const std::vector<const MacroResponse*>& rows = size_rows.second;  // C++17 lambdas cannot capture a structured binding
    auto stat = [&](double MacroResponse::*field) {
      double mean = 0, sq = 0;
      for (const MacroResponse* r : rows) mean += r->*field / static_cast<double>(rows.size());
      for (const MacroResponse* r : rows) sq += (r->*field - mean) * (r->*field - mean);
      const double sd = rows.size() > 1 ? std::sqrt(sq / static_cast<double>(rows.size() - 1)) : 0.0;
      return std::pair<double, double>{mean, sd};
    };
    const auto [E, sE] = stat(&MacroResponse::E_M_Pa);
    const auto [nu, snu] = stat(&MacroResponse::nu_M);
    const auto [sf, ssf] = stat(&MacroResponse::sigma_f_M_Pa);
    std::printf("%8zu %10.3f %8.4f %15.3f   (sd %.2f GPa, %.4f, %.2f MPa; %+.2f %%, %+.4f, %+.2f %%)\n", n, E / 1e9,
                nu, sf / 1e6, sE / 1e9, snu, ssf / 1e6, 100 * (E / t.E_M_Pa - 1), nu - t.nu_M,
                100 * (sf / t.sigma_f_M_Pa - 1));
  }
}

// The table of `m` on every size and seed, printed row by row as it is computed. A destructive
// test `known` has (the search's last step, on the same sample) is not run again, and the
// search's samples (`search`, on its last size) are not packed again.
std::vector<MacroResponse> convergence_table(const CalibrateArgs& a, const dem::Material& m,
                                             const std::vector<MacroResponse>& known = {},
                                             SampleCache* search = nullptr) {
  std::vector<MacroResponse> table;
  print_header();
  for (std::size_t n : a.table_elements) {
    SampleCache own(a.settings.box_side_m);  // one size at a time in memory
    SampleCache& cache = search && n == a.settings.search_elements.back() ? *search : own;
    for (std::uint64_t seed : a.settings.seeds) {
      CalibrationSettings one = a.settings;
      one.seeds = {seed};
      const std::size_t size = cache.get(n, seed).size();
      const auto k = std::find_if(known.begin(), known.end(),
                                  [&](const MacroResponse& r) { return r.elements == size && r.seed == seed; });
      const bool strength = std::isfinite(m.sigma_f_mu_Pa) && k == known.end();
      mean_response(cache, m, n, one, strength ? Tests::both : Tests::elastic, &table);
      if (k != known.end()) table.back().sigma_f_M_Pa = k->sigma_f_M_Pa;
      print_row(table.back());
    }
  }
  print_means(table, a.targets);
  return table;
}

// The material a search starts from or a check reads, with --fracture-energy applied, checked
// to have what --failure-rule needs (exit 2 naming the options).
void check_rule_inputs(const CalibrateArgs& a, dem::Material& m, const std::string& file) {
  if (a.fracture_energy > 0) m.fracture_energy_J_per_m2 = a.fracture_energy;
  if (a.settings.failure_rule == dem::FailureRule::nonlocal)
    throw std::invalid_argument("--failure-rule nonlocal: calibrate does not take the nonlocal rule's radius; "
                                "expected paper or softening");
  if (a.settings.failure_rule == dem::FailureRule::softening && !(m.fracture_energy_J_per_m2 > 0))
    throw std::invalid_argument(
        "--failure-rule softening needs the fracture energy G_f: give --fracture-energy [J/m^2, > 0]" +
        (file.empty() ? std::string() : " (" + file + " has no material.fracture_energy_J_per_m2)"));
}

void print_material(const dem::Material& m, const std::string& file, dem::FailureRule rule) {
  std::printf("%s (%s): E_mu = %.5g Pa, R_mu = %.5f, sigma_f_mu = %.5g Pa\n", m.name.c_str(), file.c_str(), m.E_mu_Pa,
              m.R_mu, m.sigma_f_mu_Pa);
  std::printf("failure rule %s", rule_name(rule));
  if (rule == dem::FailureRule::softening) std::printf(" (G_f = %.5g J/m^2)", m.fracture_energy_J_per_m2);
  std::printf("\n");
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("calibrate", "find E_mu, R_mu, sigma_f_mu for macro targets (E_M, nu_M, sigma_M_f)");
  auto a = std::make_shared<CalibrateArgs>();
  a->start.E_mu_Pa = 5.2e12;
  a->start.R_mu = 0.1;
  a->start.alpha_mu_per_K = 11.6e-6;
  a->start.density_kg_per_m3 = 2570;
  a->start.sigma_f_mu_Pa = 60e6;
  cmd->add_option("--name", a->name, "material name")->capture_default_str();
  cmd->add_option("--E", a->targets.E_M_Pa, "target E_M [Pa]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--nu", a->targets.nu_M, "target nu_M")->capture_default_str()->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--sigma-f", a->targets.sigma_f_M_Pa, "target sigma_M_f [Pa]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--alpha", a->start.alpha_mu_per_K, "alpha_mu [1/K] (not calibrated: eq. 24)")->capture_default_str();
  cmd->add_option("--density", a->start.density_kg_per_m3, "density [kg/m^3]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--start-E-mu", a->start.E_mu_Pa, "initial E_mu [Pa]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--start-R-mu", a->start.R_mu, "initial R_mu")->capture_default_str()->check(CLI::Range(0.01, 2.0));
  cmd->add_option("--start-sigma-f-mu", a->start.sigma_f_mu_Pa, "initial sigma_f_mu [Pa]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--search-elements", a->settings.search_elements, "sample sizes of the search, coarse to fine")->capture_default_str();
  cmd->add_option("--seeds", a->settings.seeds, "packing seeds averaged at each step")->capture_default_str();
  cmd->add_option("--table-elements", a->table_elements, "sizes of the final convergence table (Figure 11)")->capture_default_str();
  add_threads_option(*cmd, a->settings.threads, std::to_string(a->settings.threads))->capture_default_str();
  cmd->add_option("--out", a->out, "material file to write (YAML)");
  const std::vector<std::string> rules(std::begin(dem::kFailureRuleNames), std::end(dem::kFailureRuleNames));
  auto* rule = cmd->add_option("--failure-rule", a->rule,
                               "the failure rule of the destructive tests, which sigma_f_mu is calibrated for "
                               "(`failure.rule`: paper or softening; written as the file's calibration.failure_rule). "
                               "With --check: the file's calibration.failure_rule unless given")
                   ->check(CLI::IsMember(rules))
                   ->capture_default_str();
  cmd->add_option("--fracture-energy", a->fracture_energy,
                  "G_f [J/m^2] of the softening rule (material.fracture_energy_J_per_m2); default: the material "
                  "file's (--check, --elastic-from)")
      ->check(CLI::PositiveNumber);
  auto* check = cmd->add_option("--check", a->check,
                                "a material file: no search, only its Figure 11 table on --table-elements x --seeds "
                                "against the targets")->check(CLI::ExistingFile);
  cmd->add_option("--elastic-from", a->elastic_from,
                  "a material file whose E_mu, R_mu (and the values not calibrated) are kept: only sigma_f_mu is "
                  "searched, from --start-sigma-f-mu or the file's, on the last --search-elements (E_M and nu_M "
                  "do not depend on the failure rule)")
      ->check(CLI::ExistingFile)
      ->excludes(check)
      ->excludes("--start-E-mu")
      ->excludes("--start-R-mu")
      ->excludes("--alpha")
      ->excludes("--density");
  cmd->callback([&exit_code, a, cmd, rule] {
    exit_code = guarded([&] {
      const auto name = std::find(std::begin(dem::kFailureRuleNames), std::end(dem::kFailureRuleNames), a->rule);
      a->settings.failure_rule = static_cast<dem::FailureRule>(name - std::begin(dem::kFailureRuleNames));
      const auto t0 = std::chrono::steady_clock::now();
      auto took = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
      if (!a->check.empty()) {
        dem::Material m = dem::read_material_file(a->check);
        if (rule->count() == 0) a->settings.failure_rule = dem::read_calibrated_failure_rule(a->check);
        check_rule_inputs(*a, m, a->check);
        print_material(m, a->check, a->settings.failure_rule);
        convergence_table(*a, m);
        std::printf("table took %.0f s\n", took());
        return;
      }
      const auto log = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
      };
      SampleCache cache(a->settings.box_side_m);
      std::vector<MacroResponse> strength_rows;
      dem::Material m;
      if (!a->elastic_from.empty()) {
        m = dem::read_material_file(a->elastic_from);
        if (cmd->count("--name") > 0) m.name = a->name;
        a->name = m.name;
        if (cmd->count("--start-sigma-f-mu") > 0 || !std::isfinite(m.sigma_f_mu_Pa))
          m.sigma_f_mu_Pa = a->start.sigma_f_mu_Pa;
        check_rule_inputs(*a, m, a->elastic_from);
        print_material(m, a->elastic_from, a->settings.failure_rule);
        m = calibrate_strength(cache, m, a->targets, a->settings, log, &strength_rows);
      } else {
        a->start.name = a->name;
        check_rule_inputs(*a, a->start, "");
        m = calibrate(cache, a->start, a->targets, a->settings, log, &strength_rows);
      }
      std::printf("calibrated %s: E_mu = %.5g Pa, R_mu = %.5f, sigma_f_mu = %.9g Pa (failure rule %s)\n",
                  a->name.c_str(), m.E_mu_Pa, m.R_mu, m.sigma_f_mu_Pa, rule_name(a->settings.failure_rule));
      const std::vector<MacroResponse> table = convergence_table(*a, m, strength_rows, &cache);
      if (!a->out.empty()) write_file_atomically(a->out, material_yaml(*a, m, table));
      std::printf("calibration took %.0f s\n", took());
    });
  });
}

}  // namespace thermodem
