#include "thermodem/thermal/conduction.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

// The series conductivity of two half-cells of equal length: 2 a b / (a + b) (0 when both are 0).
double series_conductivity(double a, double b) { return a + b > 0 ? 2.0 * a * b / (a + b) : 0.0; }

void check_material(const Material& m) {
  if (!(m.conductivity_W_per_m_K >= 0) || !std::isfinite(m.conductivity_W_per_m_K))
    throw std::invalid_argument("thermal: material " + m.name + ": conductivity_W_per_m_K must be finite and >= 0");
  if (!(m.specific_heat_J_per_kg_K > 0) || !std::isfinite(m.specific_heat_J_per_kg_K) || !(m.density_kg_per_m3 > 0))
    throw std::invalid_argument("thermal: material " + m.name +
                                ": specific_heat_J_per_kg_K and density_kg_per_m3 must be finite and > 0");
}

void check_face(const FaceBoundary& f, int face) {
  const std::string where = std::string("thermal: face ") + kFaceNames[face] + ": ";
  switch (f.kind) {
    case FaceCondition::adiabatic: return;
    case FaceCondition::temperature:
      if (!(f.T_K > 0) || !std::isfinite(f.T_K)) throw std::invalid_argument(where + "T_K must be finite and > 0");
      return;
    case FaceCondition::flux:
      if (!std::isfinite(f.q_W_per_m2)) throw std::invalid_argument(where + "q_W_per_m2 must be finite");
      return;
    case FaceCondition::convection:
      if (!(f.T_K > 0) || !std::isfinite(f.T_K)) throw std::invalid_argument(where + "T_inf_K must be finite and > 0");
      if (!(f.h_W_per_m2_K >= 0) || !std::isfinite(f.h_W_per_m2_K))
        throw std::invalid_argument(where + "h_W_per_m2_K must be finite and >= 0");
      return;
  }
  throw std::invalid_argument(where + "unknown condition");
}

// The half cell's resistance times area between an element's centre and a box face: its
// distance d (floored at 1e-6 of the cell's size, so that a centre on the plane takes the face's
// temperature to 1e-6 instead of an infinite conductance) over its conductivity k (inf for k 0).
double half_cell(double d, double k, double cell) {
  return k > 0 ? std::max(d, 1e-6 * cell) / k : std::numeric_limits<double>::infinity();
}

// An element's conductance to face `f`'s temperature through its share `area` and its half cell.
double face_conductance(const FaceBoundary& f, double area, double half) {
  if (f.kind != FaceCondition::temperature && f.kind != FaceCondition::convection) return 0.0;
  if (!std::isfinite(half)) return 0.0;
  if (f.kind == FaceCondition::temperature) return area / half;
  return f.h_W_per_m2_K > 0 ? area / (1.0 / f.h_W_per_m2_K + half) : 0.0;
}

}  // namespace

ThermalNetwork::ThermalNetwork(const Engine& engine, const ThermalSettings& settings, int threads)
    : settings_(settings), threads_(std::max(1, threads)) {
  const ElementStore& el = engine.elements();
  const BondStore& B = engine.bonds();
  const auto& materials = engine.materials();
  for (const Material& m : materials) check_material(m);
  for (int f = 0; f < kFaceCount; ++f) check_face(settings.faces[f], f);
  const double keep = settings.broken_conductance_fraction;
  if (!(keep >= 0 && keep <= 1))
    throw std::invalid_argument("thermal: broken_conductance_fraction must be in [0, 1], got " + std::to_string(keep));
  if (!(settings.explicit_safety > 0 && settings.explicit_safety <= 1))
    throw std::invalid_argument("thermal: explicit_safety must be in (0, 1], got " +
                                std::to_string(settings.explicit_safety));
  const std::size_t n = el.size(), nb = B.size();
  auto k_of = [&](Index e) { return materials[el.phase[e]].conductivity_W_per_m_K; };
  capacity_.resize(n);
  for (std::size_t e = 0; e < n; ++e) {
    const Material& m = materials[el.phase[e]];
    capacity_[e] = m.density_kg_per_m3 * m.specific_heat_J_per_kg_K * engine.element_volume(static_cast<Index>(e));
  }
  i_ = B.i;
  j_ = B.j;
  conductance_.resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
    conductance_[b] = B.facet_area[b] / B.l0[b] * series_conductivity(k_of(B.i[b]), k_of(B.j[b]));
  adjacency_ = Adjacency::build(n, i_, j_);
  const Vec3 lo = engine.box_min(), hi = engine.box_max();
  const auto shares = box_face_shares(el.reference_position, lo, hi, team_, threads_);
  for (int f = 0; f < kFaceCount; ++f) {
    const FaceBoundary& fb = settings.faces[f];
    const int axis = f / 2;
    const double plane = f % 2 ? hi[axis] : lo[axis];
    for (const BoxFaceShare& s : shares[f]) {
      const double d = std::fabs(el.reference_position.component(axis)[s.element] - plane);
      const double half = half_cell(d, k_of(s.element), std::cbrt(engine.element_volume(s.element)));
      face_[f].push_back({s.element, s.area_m2, face_conductance(fb, s.area_m2, half), half});
    }
  }
  update_broken(B.broken);  // the active conductances, then the faces' sums
}

void ThermalNetwork::set_face(Face f, const FaceBoundary& condition) {
  const int k = static_cast<int>(f);
  check_face(condition, k);
  settings_.faces[k] = condition;
  for (FaceTerm& t : face_[k]) t.conductance_W_per_K = face_conductance(condition, t.area_m2, t.half_cell_m2_K_per_W);
  sum_faces();
}

// Face by face, in face order: the same sums whether built or set again.
void ThermalNetwork::sum_faces() {
  face_diagonal_.assign(capacity_.size(), 0.0);
  face_source_.assign(capacity_.size(), 0.0);
  for (int f = 0; f < kFaceCount; ++f) {
    const FaceBoundary& fb = settings_.faces[f];
    for (const FaceTerm& t : face_[f]) {
      face_diagonal_[t.element] += t.conductance_W_per_K;
      face_source_[t.element] +=
          fb.kind == FaceCondition::flux ? fb.q_W_per_m2 * t.area_m2 : t.conductance_W_per_K * fb.T_K;
    }
  }
  stable_dt_ = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < size(); ++e) {
    double g = face_diagonal_[e];
    for (std::uint32_t k = adjacency_.offset[e]; k < adjacency_.offset[e + 1]; ++k) g += active_[adjacency_.entry[k] >> 1];
    if (g > 0) stable_dt_ = std::min(stable_dt_, capacity_[e] / g);
  }
}

double ThermalNetwork::total_capacity() const {
  double c = 0;
  for (const double x : capacity_) c += x;
  return c;
}

double ThermalNetwork::face_area(Face f) const {
  double a = 0;
  for (const FaceTerm& t : face_[static_cast<int>(f)]) a += t.area_m2;
  return a;
}

void ThermalNetwork::update_broken(const std::vector<std::uint8_t>& broken) {
  if (broken.size() != conductance_.size())
    throw std::invalid_argument("thermal: the broken flags do not match the network's bonds");
  active_.resize(conductance_.size());
  for (std::size_t b = 0; b < conductance_.size(); ++b)
    active_[b] = broken[b] ? settings_.broken_conductance_fraction * conductance_[b] : conductance_[b];
  sum_faces();
}

// Per element, its bonds in bond order (the CSR adjacency), then its faces: one fixed order, each
// element written by one member, so the result does not depend on the thread count.
void ThermalNetwork::heat_inflow(const std::vector<double>& T, std::vector<double>& out) const {
  const std::size_t n = size();
  out.resize(n);
  const int nt = static_cast<std::ptrdiff_t>(n) >= kParallelMinimum ? threads_ : 1;
  team_.run(nt, [&](int t, int count) {
    for (std::size_t e = n * t / count; e < n * (t + 1) / count; ++e) {
      double q = 0;
      for (std::uint32_t k = adjacency_.offset[e]; k < adjacency_.offset[e + 1]; ++k) {
        const std::uint32_t b = adjacency_.entry[k] >> 1;
        const Index other = adjacency_.entry[k] & 1u ? i_[b] : j_[b];
        q += active_[b] * (T[other] - T[e]);
      }
      out[e] = q + (face_source_[e] - face_diagonal_[e] * T[e]);
    }
  });
}

void ThermalNetwork::step(std::vector<double>& T, double dt) const {
  if (T.size() != size())
    throw std::invalid_argument("thermal: " + std::to_string(T.size()) + " temperatures for " +
                                std::to_string(size()) + " elements");
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("thermal: the step must be finite and > 0");
  if (settings_.scheme == ThermalScheme::explicit_euler) explicit_step(T, dt);
  else implicit_step(T, dt);
}

void ThermalNetwork::explicit_step(std::vector<double>& T, double dt) const {
  const double limit = stable_time_step();
  if (dt > limit)
    throw std::invalid_argument("thermal: explicit step " + std::to_string(dt) + " s exceeds the stable step " +
                                std::to_string(limit) + " s (min C_i / sum G_ij)");
  std::vector<double> q;
  heat_inflow(T, q);
  for (std::size_t e = 0; e < size(); ++e) T[e] += dt * q[e] / capacity_[e];
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// C / dt + L (inv_dt 0: L alone): L the network's conductance matrix with the faces' diagonal.
SparseMatrix system_matrix(const std::vector<Index>& i, const std::vector<Index>& j, const std::vector<double>& g,
                           const std::vector<double>& capacity, const std::vector<double>& face, double inv_dt) {
  const std::size_t n = capacity.size();
  std::vector<double> diagonal(n);
  for (std::size_t e = 0; e < n; ++e) diagonal[e] = capacity[e] * inv_dt + face[e];
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(n + 2 * g.size());
  for (std::size_t b = 0; b < g.size(); ++b) {
    if (g[b] == 0) continue;
    diagonal[i[b]] += g[b];
    diagonal[j[b]] += g[b];
    entries.emplace_back(i[b], j[b], -g[b]);
    entries.emplace_back(j[b], i[b], -g[b]);
  }
  for (std::size_t e = 0; e < n; ++e) entries.emplace_back(e, e, diagonal[e]);
  SparseMatrix a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

// Solves a x = rhs by Jacobi-preconditioned CG from x = 0; adds x to T.
void solve_into(const SparseMatrix& a, const std::vector<double>& rhs, double tolerance, std::vector<double>& T) {
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(tolerance);
  cg.setMaxIterations(std::max<Eigen::Index>(1000, 10 * a.rows()));
  cg.compute(a);
  const Eigen::Map<const Eigen::VectorXd> b(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  const Eigen::VectorXd x = cg.solve(b);
  if (cg.info() != Eigen::Success)
    throw std::runtime_error("thermal: CG did not converge (" + std::to_string(cg.iterations()) +
                             " iterations, relative residual " + std::to_string(cg.error()) + ")");
  for (std::size_t e = 0; e < T.size(); ++e) T[e] += x[static_cast<Eigen::Index>(e)];
}

}  // namespace

void ThermalNetwork::implicit_step(std::vector<double>& T, double dt) const {
  std::vector<double> q;
  heat_inflow(T, q);
  solve_into(system_matrix(i_, j_, active_, capacity_, face_diagonal_, 1.0 / dt), q, settings_.solver_tolerance, T);
}

void ThermalNetwork::solve_steady(std::vector<double>& T) const {
  if (T.size() != size()) throw std::invalid_argument("thermal: temperatures do not match the network");
  if (std::none_of(face_diagonal_.begin(), face_diagonal_.end(), [](double g) { return g > 0; }))
    throw std::invalid_argument("thermal: a steady field needs a face with a temperature or convection condition");
  std::vector<double> q;
  heat_inflow(T, q);
  solve_into(system_matrix(i_, j_, active_, capacity_, face_diagonal_, 0.0), q, settings_.solver_tolerance, T);
}

double ThermalNetwork::heat_content(const std::vector<double>& T) const {
  double h = 0;
  for (std::size_t e = 0; e < size(); ++e) h += capacity_[e] * T[e];
  return h;
}

double ThermalNetwork::face_heat_rate(Face f, const std::vector<double>& T) const {
  const FaceBoundary& fb = settings_.faces[static_cast<int>(f)];
  double q = 0;
  for (const FaceTerm& t : face_[static_cast<int>(f)])
    q += fb.kind == FaceCondition::flux ? fb.q_W_per_m2 * t.area_m2 : t.conductance_W_per_K * (fb.T_K - T[t.element]);
  return q;
}

}  // namespace dem
