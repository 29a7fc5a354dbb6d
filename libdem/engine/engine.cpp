#include "thermodem/engine/engine.hpp"

#include "thermodem/analysis/voronoi_cells.hpp"
#include "thermodem/bonds/bond_loop.hpp"
#include "thermodem/bonds/cohesive_beam.hpp"
#include "thermodem/core/isa.hpp"
#include "thermodem/failure/softening.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dem {

Engine::Engine(const SampleGeometry& sample, std::vector<Material> materials,
               const EngineSettings& settings)
    : settings_(settings), materials_(std::move(materials)), faces_(sample.faces),
      box_min_(sample.box_min), box_max_(sample.box_max),
      temperature_K_(settings.reference_temperature_K) {
  if (materials_.empty()) throw std::invalid_argument("engine: no material given");
  chosen_isa();  // a bad THERMODEM_ISA fails here, before any work
  check_failure_rule();  // so does a rule without the material values it needs
  init_elements(sample);
  init_bonds(sample);
  adjacency_ = Adjacency::build(el_.size(), bonds_.i, bonds_.j);
  set_threads(settings.threads);
  init_facets();
  init_failure();
  critical_ = critical_time_step(el_, bonds_, settings.safety_factor_k);
  double& dt = settings_.integrator.time_step_s;
  if (dt <= 0) {
    dt = critical_.dt_s;
  } else if (dt > critical_.dt_s) {
    std::ostringstream msg;
    msg << "requested time step " << dt << " s exceeds the critical time step " << critical_.dt_s
        << " s (eq. 10: min t_os = " << critical_.t_os_min_s << " s, " << critical_.governing
        << " mode, k = " << settings.safety_factor_k << ")";
    throw std::invalid_argument(msg.str());
  }
  refresh_forces();
}

Engine::Engine(EngineState st, int threads)
    : settings_(st.settings), materials_(std::move(st.materials)), el_(std::move(st.elements)),
      bonds_{std::move(st.bonds), BondGeometry{}}, break_log_(std::move(st.break_log)), breaking_(st.breaking),
      faces_(std::move(st.faces)), box_min_(st.box_min), box_max_(st.box_max),
      temperature_K_(st.temperature_K), temperature_field_K_(std::move(st.temperature_field_K)),
      iteration_(st.iteration) {
  chosen_isa();  // a bad THERMODEM_ISA fails here, before any work
  check_failure_rule();  // so does a rule without the material values it needs
  if (threads > 0) settings_.threads = threads;
  const std::size_t n = el_.size(), nb = bonds_.size();
  auto sized = [](std::size_t have, std::size_t want, const std::string& what) {
    if (have != want)
      throw std::invalid_argument(std::string("engine state: ") + what + " has " + std::to_string(have) +
                                  " entries, expected " + std::to_string(want));
  };
  for_each_element_array([&](const auto& a) { sized((el_.*a.member).size(), n, std::string("elements.") + a.name); });
  for_each_bond_state_array([&](const auto& a) { sized((bonds_.*a.member).size(), nb, std::string("bonds.") + a.name); });
  for (std::size_t b = 0; b < nb; ++b) {
    if (!(bonds_.i[b] < bonds_.j[b] && bonds_.j[b] < n))
      throw std::invalid_argument("engine state: bond " + std::to_string(b) + " has bad ends");
    if (bonds_.material[b] >= materials_.size())
      throw std::invalid_argument("engine state: bond " + std::to_string(b) + " has no material");
  }
  for (std::size_t e = 0; e < n; ++e)
    if (el_.phase[e] >= materials_.size())
      throw std::invalid_argument("engine state: element " + std::to_string(e) + " has no material");
  for (const auto& f : faces_)
    for (Index e : f)
      if (e >= n) throw std::invalid_argument("engine state: a face set names a missing element");
  if (!temperature_field_K_.empty()) sized(temperature_field_K_.size(), n, "temperature_field");
  bonds_.classes = bond_classes(materials_, settings_.interface_bonds == InterfaceBonds::series);
  derive_bond_geometry(el_, bonds_);
  adjacency_ = Adjacency::build(n, bonds_.i, bonds_.j);
  set_threads(settings_.threads);
  init_facets();
  init_failure();
  derive_free_offsets();  // needs the element volumes
  for (std::size_t k = 0; k < bonds_.softening.size(); ++k) {
    const SofteningBond& sb = bonds_.softening[k];
    if (sb.bond >= nb || bonds_.broken[sb.bond] || sb.element >= n ||
        (k > 0 && bonds_.softening[k - 1].bond >= sb.bond))
      throw std::invalid_argument("engine state: softening entry " + std::to_string(k) +
                                  " names a missing, broken or repeated bond, or a missing element");
  }
  derive_softening_keep(bonds_);
  broken_count_ = static_cast<std::size_t>(std::count(bonds_.broken.begin(), bonds_.broken.end(), 1));
  sum_crack_area();
  critical_ = critical_time_step(el_, bonds_, settings_.safety_factor_k);
  if (!(settings_.integrator.time_step_s > 0))
    throw std::invalid_argument("engine state: the time step must be > 0");
  // The stored force sums were evaluated at the stored temperature (the best guess: forces are
  // not state).
  evaluated_dT_ = temperature_K_ - settings_.reference_temperature_K;
}

EngineState Engine::state() const {
  EngineState s;
  s.settings = settings_;
  s.materials = materials_;
  s.elements = el_;
  s.bonds = bonds_.state();
  s.faces = faces_;
  s.box_min = box_min_;
  s.box_max = box_max_;
  s.temperature_K = temperature_K_;
  s.temperature_field_K = temperature_field_K_;
  s.iteration = iteration_;
  s.breaking = breaking_;
  s.break_log = break_log_;
  return s;
}

void Engine::set_temperature(double kelvin) {
  temperature_K_ = kelvin;
  temperature_field_K_.clear();
  bonds_.free_dT.clear();
}

namespace {

// The first element whose temperature is not finite (T.size(): none), by one pass that
// vectorises, then a search where it found one.
std::size_t first_not_finite(const std::vector<double>& T) {
  bool finite = true;
  for (const double t : T) finite &= std::fabs(t) <= std::numeric_limits<double>::max();
  if (finite) return T.size();
  return static_cast<std::size_t>(std::find_if(T.begin(), T.end(), [](double t) { return !std::isfinite(t); }) - T.begin());
}

// Per bond, its free length's offset: the mean of its ends' temperatures minus T0.
struct OffsetArrays {
  const Index *__restrict i, *__restrict j;
  const double* __restrict T;
  double T0;
  double* __restrict out;
};
struct OffsetKernel {
  __attribute__((always_inline)) static void run(const OffsetArrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    // (T + T) / 2 is T exactly, so a uniform field gives the uniform pass's T - T0.
    for (std::ptrdiff_t b = begin; b < end; ++b) a.out[b] = 0.5 * (a.T[a.i[b]] + a.T[a.j[b]]) - a.T0;
  }
};

}  // namespace

void Engine::set_temperature_field(std::vector<double> kelvin) {
  if (kelvin.size() != el_.size())
    throw std::invalid_argument("engine: a temperature field of " + std::to_string(kelvin.size()) + " values for " +
                                std::to_string(el_.size()) + " elements");
  if (const std::size_t e = first_not_finite(kelvin); e < kelvin.size())
    throw std::invalid_argument("engine: the temperature field is not finite at element " + std::to_string(e));
  temperature_field_K_ = std::move(kelvin);
  derive_free_offsets();
}

void Engine::field_updated() {
  const std::vector<double>& T = temperature_field_K_;
  std::string why;
  if (T.size() != el_.size())
    why = "the updated temperature field has " + std::to_string(T.size()) + " values for " +
          std::to_string(el_.size()) + " elements";
  else if (const std::size_t e = first_not_finite(T); e < T.size())
    why = "the updated temperature field is not finite at element " + std::to_string(e);
  if (why.empty()) return derive_free_offsets();
  set_temperature(temperature_K_);
  throw std::invalid_argument("engine: " + why + "; the field is ended (uniform at its last mean, " +
                              std::to_string(temperature_K_) + " K)");
}

void Engine::derive_free_offsets() {
  if (temperature_field_K_.empty()) return;
  const std::vector<double>& T = temperature_field_K_;
  const std::size_t nb = bonds_.size();
  bonds_.free_dT.resize(nb);
  const OffsetArrays a{bonds_.i.data(), bonds_.j.data(), T.data(), settings_.reference_temperature_K,
                       bonds_.free_dT.data()};
  const auto kernel = IsaCopies<OffsetKernel, OffsetArrays>::pick(chosen_isa());
  const auto bonds = static_cast<std::ptrdiff_t>(nb);
  team_.run(sizer_.size(), [&](int t, int count) { kernel(a, bonds * t / count, bonds * (t + 1) / count); });
  double heat = 0;
  for (std::size_t e = 0; e < T.size(); ++e) heat += volume_[e] * T[e];
  if (total_volume_ > 0) temperature_K_ = heat / total_volume_;
}

double Engine::max_temperature_offset() const {
  const double T0 = settings_.reference_temperature_K;
  if (temperature_field_K_.empty()) return std::fabs(temperature_K_ - T0);
  double m = 0;
  for (double t : temperature_field_K_) m = std::max(m, std::fabs(t - T0));
  return m;
}

void Engine::init_elements(const SampleGeometry& sample) {
  const std::size_t n = sample.size();
  if (sample.radius.size() != n || sample.phase.size() != n)
    throw std::invalid_argument("engine: sample arrays of different lengths");
  el_.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const auto p = static_cast<std::size_t>(sample.phase[e]);
    if (p >= materials_.size())
      throw std::invalid_argument("engine: element " + std::to_string(e) + " has phase " +
                                  std::to_string(p) + " but no material for it");
    const double r = sample.radius[e];
    el_.position.set(e, sample.position[e]);
    el_.reference_position.set(e, sample.position[e]);
    el_.radius[e] = r;
    el_.phase[e] = static_cast<std::uint8_t>(p);
    el_.mass[e] = materials_[p].density_kg_per_m3 * 4.0 / 3.0 * kPi * r * r * r;
    el_.inertia[e] = 0.4 * el_.mass[e] * r * r;
  }
}

void Engine::init_bonds(const SampleGeometry& sample) {
  const std::size_t nb = sample.bonds.size();
  BondStore& B = bonds_;
  B.i.resize(nb);
  B.j.resize(nb);
  B.type.resize(nb);
  B.material.resize(nb);
  B.broken.assign(nb, 0);
  B.classes = bond_classes(materials_, settings_.interface_bonds == InterfaceBonds::series);
  for (std::size_t b = 0; b < nb; ++b) {
    const Index i = sample.bonds[b].i, j = sample.bonds[b].j;
    if (!(i < j && j < el_.size()))
      throw std::invalid_argument("engine: bond " + std::to_string(b) + " joins " +
                                  std::to_string(i) + " and " + std::to_string(j) +
                                  ", expected i < j < elements");
    const bool inc_i = el_.phase[i] == static_cast<std::uint8_t>(Phase::inclusion);
    const bool inc_j = el_.phase[j] == static_cast<std::uint8_t>(Phase::inclusion);
    // Section 6: a bond between the phases is a matrix bond (no interphase), or a series beam
    // with `interface_bonds: series` (its class, BondClasses).
    const BondType type = inc_i && inc_j ? BondType::inclusion
                          : inc_i || inc_j ? BondType::interface
                                           : BondType::matrix;
    const std::uint8_t mat = type == BondType::inclusion ? 1 : 0;
    B.i[b] = i;
    B.j[b] = j;
    B.type[b] = static_cast<std::uint8_t>(type);
    B.material[b] = mat;
  }
  derive_bond_geometry(el_, B);
}

void Engine::init_failure() {
  const std::size_t n = el_.size();
  double solid = 0;
  for (std::size_t e = 0; e < n; ++e) solid += el_.mass[e] / materials_[el_.phase[e]].density_kg_per_m3;
  const double box = (box_max_ - box_min_).prod();
  const double fraction = box > 0 && solid > 0 ? solid / box : 1.0;
  volume_.resize(n);
  virial_limit_.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    volume_[e] = el_.mass[e] / materials_[el_.phase[e]].density_kg_per_m3 / fraction;
    const double sigma_f = materials_[el_.phase[e]].sigma_f_mu_Pa;
    virial_limit_[e] = 6.0 * volume_[e] * sigma_f;  // infinite when unbreakable
    any_breakable_ = any_breakable_ || std::isfinite(sigma_f);
  }
  total_volume_ = 0;
  for (std::size_t e = 0; e < n; ++e) total_volume_ += volume_[e];
  virial_sum_.assign(n, 0.0);
  triggered_.reserve(n);
  directions_.reserve(n);
  if (settings_.failure_rule == FailureRule::nonlocal)
    nonlocal_ = NonlocalStress(el_, volume_, materials_, settings_.nonlocal_radius_m);
}

void Engine::check_failure_rule() const {
  if (settings_.failure_rule != FailureRule::softening) return;
  for (const Material& m : materials_)
    if (std::isfinite(m.sigma_f_mu_Pa) && !(m.fracture_energy_J_per_m2 > 0 && std::isfinite(m.fracture_energy_J_per_m2)))
      throw std::invalid_argument("engine: the softening failure rule needs a finite fracture energy > 0 for "
                                  "material '" + m.name + "' (it can break: sigma_f_mu = " +
                                  std::to_string(m.sigma_f_mu_Pa) + " Pa), got " +
                                  std::to_string(m.fracture_energy_J_per_m2) + " J/m^2");
}

void Engine::init_facets() {
  VoronoiMeasures cells = voronoi_measures(el_.reference_position, box_min_, box_max_, bonds_, adjacency_, team_, threads());
  bonds_.facet_area = std::move(cells.facet_area);
  box_face_shares_ = std::move(cells.box_face);
  double total = 0;
  for (const double a : bonds_.facet_area) total += a;
  // total < 2^(ilogb(total) + 1), so all the bonds' quanta together stay below 2^62 + bonds / 2.
  crack_quantum_m2_ = total > 0 ? std::ldexp(1.0, std::ilogb(total) + 1 - 62) : 1.0;
}

std::int64_t Engine::crack_quanta(std::size_t bond) const {
  return std::llround(bonds_.facet_area[bond] / crack_quantum_m2_);  // the division is exact
}

void Engine::sum_crack_area() {
  crack_quanta_ = 0;
  for (std::size_t b = 0; b < bonds_.size(); ++b)
    if (bonds_.broken[b]) crack_quanta_ += crack_quanta(b);
}

double Engine::crack_area_density() const {
  const double volume = (box_max_ - box_min_).prod();
  return volume > 0 ? static_cast<double>(crack_quanta_) * crack_quantum_m2_ / volume : 0.0;
}

double Engine::dissipated_crack_area_density() const {
  const double volume = (box_max_ - box_min_).prod();
  if (!(volume > 0)) return 0.0;
  double partial = 0;  // m^2
  for (const SofteningBond& s : bonds_.softening)
    partial += bonds_.facet_area[s.bond] *
               softening_dissipated_share(s.peak_opening_m, s.final_opening_m, s.max_opening_m);
  return crack_area_density() + partial / volume;
}

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
std::size_t bytes(const Vec3Array& a) { return bytes(a.x) + bytes(a.y) + bytes(a.z); }
std::size_t bytes(const QuatArray& a) { return bytes(a.w) + bytes(a.x) + bytes(a.y) + bytes(a.z); }
}  // namespace

std::size_t Engine::memory_bytes() const {
  std::size_t n = 0;
  for_each_element_array([&](const auto& a) { n += bytes(el_.*a.member); });
  for_each_bond_state_array([&](const auto& a) { n += bytes(bonds_.*a.member); });
  for_each_bond_derived_array([&](const auto& a) { n += bytes(bonds_.*a.member); });
  n += bytes(adjacency_.offset) + bytes(adjacency_.entry) + bytes(adjacency_.first_bond);
  n += bytes(bonds_.softening);
  n += bytes(volume_) + bytes(virial_limit_) + bytes(virial_sum_) + bytes(triggered_) + bytes(directions_) +
       bytes(break_log_) + nonlocal_.memory_bytes() + softening_scratch_.memory_bytes();
  for (const auto& f : faces_) n += bytes(f);
  for (const auto& f : box_face_shares_) n += bytes(f);
  return n + pass_.memory_bytes();
}

Mat3 Engine::element_stress(Index e) const {
  return equivalent_stress(el_, bonds_, adjacency_, e, volume_[e], evaluated_dT_);
}

void Engine::check_failure() {
  if (!breaking_ || !any_breakable_) return;
  triggered_.clear();
  const bool nonlocal = settings_.failure_rule == FailureRule::nonlocal;
  if (nonlocal)
    nonlocal_.trigger(virial_sum_.data(), virial_limit_, triggered_, team_, sizer_.size());
  else
    for (std::size_t e = 0; e < el_.size(); ++e)  // eq. (14): (1/3) tr sigma_i >= sigma_f
      if (virial_sum_[e] >= virial_limit_[e]) triggered_.push_back(static_cast<Index>(e));
  const bool softening = settings_.failure_rule == FailureRule::softening;
  if (triggered_.empty() && !(softening && !bonds_.softening.empty())) return;
  // Every triggered element's direction comes from the same, unbroken state, so the outcome
  // does not depend on the order in which they break.
  directions_.clear();
  const auto stress = [this](Index j) { return element_stress(j); };
  for (Index e : triggered_)
    directions_.push_back(principal_direction(nonlocal ? nonlocal_.averaged_stress(e, stress) : element_stress(e)));
  const std::size_t logged = break_log_.size();
  if (softening) {
    const SofteningStep step{triggered_,    directions_,   materials_, virial_sum_.data(),     volume_.data(),
                             evaluated_dT_, iteration_, temperature_K_, softening_scratch_};
    broken_count_ += soften(el_, bonds_, adjacency_, step, break_log_);
  }
  for (std::size_t k = 0; k < triggered_.size() && !softening; ++k) {
    const Index e = triggered_[k];
    BreakEvent ev;
    ev.iteration = iteration_;
    ev.temperature_K = temperature_K_;
    ev.element = e;
    ev.position = el_.position.get(e);
    ev.hydrostatic_Pa = nonlocal ? nonlocal_.hydrostatic(e) : virial_sum_[e] / (6.0 * volume_[e]);
    broken_count_ += break_tensile_half(el_, bonds_, adjacency_, e, directions_[k], ev, break_log_);
  }
  for (std::size_t k = logged; k < break_log_.size(); ++k) crack_quanta_ += crack_quanta(break_log_[k].bond);
}

std::size_t Engine::apply_failure() {
  const std::size_t before = broken_count_;
  check_failure();
  return broken_count_ - before;
}

// A sample below kParallelMinimum elements runs its loops on one thread whatever the size: its
// team is not measured.
void Engine::set_threads(int threads) {
  if (threads < 0) throw std::invalid_argument("engine: threads must be >= 0, got " + std::to_string(threads));
  const bool parallel = static_cast<std::ptrdiff_t>(el_.size()) >= kParallelMinimum;
  const int most = threads > 0 ? threads : std::max(1, omp_get_max_threads());
  requested_threads_ = threads;
  sizer_ = parallel ? TeamSizer::adaptive(most) : TeamSizer::fixed(threads > 0 ? threads : 1);
}

void Engine::pin_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("engine: pinned threads must be >= 1, got " + std::to_string(threads));
  requested_threads_ = threads;
  sizer_ = TeamSizer::fixed(threads);
}

void Engine::refresh_forces() {
  evaluated_dT_ = temperature_K_ - settings_.reference_temperature_K;
  pass_.evaluate_and_gather(el_, bonds_, adjacency_, virial_sum_.data(), evaluated_dT_, team_, sizer_.size());
}

// Bonds broken here stop carrying load from the next force evaluation on: the forces already
// gathered in this iteration still include them.
void Engine::iterate(std::size_t n) {
  using Clock = std::chrono::steady_clock;
  // A team sized by measurement times every iteration; so does a phase timer.
  const bool timed = phases_ || sizer_.adapts();
  Clock::time_point last = timed ? Clock::now() : Clock::time_point{};
  // With a phase timer set, adds the time since the previous lap to one of its parts.
  const auto lap = [&](double IterationPhases::*part) {
    if (!phases_) return;
    const Clock::time_point now = Clock::now();
    phases_->*part += std::chrono::duration<double>(now - last).count();
    last = now;
  };
  Clock::time_point start = last;
  for (std::size_t k = 0; k < n; ++k) {
    const int threads = sizer_.size();
    integrate_predict(el_, settings_.integrator, team_, threads);
    lap(&IterationPhases::predict_s);
    refresh_forces();
    lap(&IterationPhases::forces_s);
    check_failure();
    lap(&IterationPhases::failure_s);
    integrate_correct(el_, settings_.integrator, team_, threads);
    lap(&IterationPhases::correct_s);
    ++iteration_;
    if (sizer_.adapts()) {
      const Clock::time_point now = phases_ ? last : Clock::now();
      sizer_.record(std::chrono::duration<double>(now - start).count());
      start = now;
    }
  }
}

void Engine::impose_face_velocity(Face face, int axis, double v) {
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << axis);
  double* vel = el_.velocity.component(axis);
  for (Index e : faces_[static_cast<int>(face)]) {
    el_.fixed[e] |= bit;
    vel[e] = v;
  }
}

void Engine::release_constraints() { std::fill(el_.fixed.begin(), el_.fixed.end(), kFreeDofs); }

double Engine::kinetic_energy() const {
  double k = 0;
  for (std::size_t e = 0; e < el_.size(); ++e)
    k += 0.5 * el_.mass[e] * el_.velocity.get(e).squaredNorm() +
         0.5 * el_.inertia[e] * el_.angular_velocity.get(e).squaredNorm();
  return k;
}

double Engine::elastic_energy() const {
  return bond_energy(el_, bonds_, temperature_K_ - settings_.reference_temperature_K);
}

}  // namespace dem
