#include "thermodem/thermal/conduction.hpp"

#include "thermodem/core/isa.hpp"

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

constexpr std::uint32_t kPadding = 0xffffffffu;

// The inflow loop over chunks [begin, end) of the sliced ELLPACK slots (conduction.hpp): lane l
// of a chunk sums its element's slots in order, so each vector lane gives the scalar sum's bits.
template <std::size_t L>
struct InflowArrays {
  const std::uint32_t* __restrict slot_start;
  const Index* __restrict lane;  // the element of each lane
  const Index* __restrict neighbour;
  const double *__restrict g, *__restrict T, *__restrict source, *__restrict diagonal, *__restrict capacity;
  double* __restrict out;
  std::size_t n;
  double dt;  // > 0: out is T + dt inflow / C
};

template <std::size_t L>
struct InflowKernel {
  __attribute__((always_inline)) static void run(const InflowArrays<L>& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    for (std::ptrdiff_t c = begin; c < end; ++c) {
      const std::size_t p0 = L * static_cast<std::size_t>(c);
      double te[L], q[L];
      for (std::size_t l = 0; l < L; ++l) {
        te[l] = a.T[a.lane[p0 + l]];
        q[l] = 0;
      }
      for (std::uint32_t s = a.slot_start[c]; s < a.slot_start[c + 1]; s += L)
        for (std::size_t l = 0; l < L; ++l) q[l] += a.g[s + l] * (a.T[a.neighbour[s + l]] - te[l]);
      const std::size_t m = std::min(L, a.n - p0);
      for (std::size_t l = 0; l < m; ++l) {
        const Index e = a.lane[p0 + l];
        const double in = q[l] + (a.source[e] - a.diagonal[e] * te[l]);
        a.out[e] = a.dt > 0 ? te[l] + a.dt * in / a.capacity[e] : in;
      }
    }
  }
};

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
  // The lanes: the elements by decreasing bond count within each window of kWindow (stable),
  // so that a chunk's elements have about as many bonds each and its rows little padding.
  const Adjacency adjacency = Adjacency::build(n, i_, j_);
  const auto degree = [&](Index e) { return adjacency.offset[e + 1] - adjacency.offset[e]; };
  const std::size_t chunks = (n + kLanes - 1) / kLanes;
  lane_.resize(chunks * kLanes);
  for (std::size_t p = 0; p < n; ++p) lane_[p] = static_cast<Index>(p);
  for (std::size_t w = 0; w < n; w += kWindow)
    std::stable_sort(lane_.begin() + static_cast<std::ptrdiff_t>(w),
                     lane_.begin() + static_cast<std::ptrdiff_t>(std::min(n, w + kWindow)),
                     [&](Index a, Index b) { return degree(a) > degree(b); });
  for (std::size_t p = n; p < lane_.size(); ++p) lane_[p] = lane_[n - 1];  // padding lanes: a real element
  // The slots: chunk by chunk, row k of a chunk each lane's element's k-th bond in CSR order.
  slot_start_.assign(chunks + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c) {
    std::uint32_t width = 0;
    for (std::size_t p = kLanes * c; p < std::min(n, kLanes * (c + 1)); ++p) width = std::max(width, degree(lane_[p]));
    slot_start_[c + 1] = slot_start_[c] + width * static_cast<std::uint32_t>(kLanes);
    for (std::uint32_t k = 0; k < width; ++k)
      for (std::size_t l = 0; l < kLanes; ++l) {
        const Index e = lane_[kLanes * c + l];
        const bool real = kLanes * c + l < n && k < degree(e);
        const std::uint32_t entry = real ? adjacency.entry[adjacency.offset[e] + k] : 0;
        const std::uint32_t b = entry >> 1;
        slot_bond_.push_back(real ? b : kPadding);
        slot_neighbour_.push_back(real ? (entry & 1u ? i_[b] : j_[b]) : e);
      }
  }
  const Vec3 lo = engine.box_min(), hi = engine.box_max();
  const auto& shares = engine.box_face_shares();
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

ThermalNetwork::~ThermalNetwork() = default;
ThermalNetwork::ThermalNetwork(ThermalNetwork&&) noexcept = default;
ThermalNetwork& ThermalNetwork::operator=(ThermalNetwork&&) noexcept = default;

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
  for (std::size_t p = 0; p < size(); ++p) {
    const std::size_t c = p / kLanes, l = p % kLanes, e = lane_[p];
    double g = face_diagonal_[e];
    for (std::uint32_t s = slot_start_[c]; s < slot_start_[c + 1]; s += kLanes) g += slot_g_[s + l];
    if (g > 0) stable_dt_ = std::min(stable_dt_, capacity_[e] / g);
  }
  implicit_.reset();  // its matrix holds the old conductances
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
  slot_g_.resize(slot_bond_.size());
  for (std::size_t s = 0; s < slot_bond_.size(); ++s) slot_g_[s] = slot_bond_[s] == kPadding ? 0.0 : active_[slot_bond_[s]];
  sum_faces();
}

// Per element, its bonds in bond order (the CSR adjacency), then its faces: one fixed order, each
// element written by one member, so the result does not depend on the thread count.
void ThermalNetwork::inflow(const std::vector<double>& T, double dt, std::vector<double>& out) const {
  const std::size_t n = size();
  out.resize(n);
  if (n == 0) return;
  const InflowArrays<kLanes> a{slot_start_.data(),  lane_.data(),          slot_neighbour_.data(),
                               slot_g_.data(),      T.data(),              face_source_.data(),
                               face_diagonal_.data(), capacity_.data(),    out.data(), n, dt};
  const auto kernel = IsaCopies<InflowKernel<kLanes>, InflowArrays<kLanes>>::pick(chosen_isa());
  const std::size_t chunks = slot_start_.size() - 1;
  const int nt = static_cast<std::ptrdiff_t>(n) >= kParallelMinimum ? threads_ : 1;
  team_.run(nt, [&](int t, int count) {
    kernel(a, static_cast<std::ptrdiff_t>(chunks * t / count), static_cast<std::ptrdiff_t>(chunks * (t + 1) / count));
  });
}

void ThermalNetwork::heat_inflow(const std::vector<double>& T, std::vector<double>& out) const { inflow(T, 0.0, out); }

void ThermalNetwork::step(std::vector<double>& T, double dt) const {
  if (T.size() != size())
    throw std::invalid_argument("thermal: " + std::to_string(T.size()) + " temperatures for " +
                                std::to_string(size()) + " elements");
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("thermal: the step must be finite and > 0");
  if (settings_.scheme == ThermalScheme::explicit_euler) explicit_step(T, dt);
  else implicit_step(T, dt);
}

void ThermalNetwork::step(Engine& engine, double dt) const {
  engine.update_temperature_field([&](std::vector<double>& T) { step(T, dt); });
}

void ThermalNetwork::explicit_step(std::vector<double>& T, double dt) const {
  const double limit = stable_time_step();
  if (dt > limit)
    throw std::invalid_argument("thermal: explicit step " + std::to_string(dt) + " s exceeds the stable step " +
                                std::to_string(limit) + " s (min C_i / sum G_ij)");
  inflow(T, dt, scratch_);
  T.swap(scratch_);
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

}  // namespace

namespace {

// The product with a symmetric matrix stored by compressed columns: entry i sums column i (row
// i) in stored order, as Eigen's row-major sparse product does in ConjugateGradient<Lower |
// Upper> (the same bits), split by rows over a team of the engine's kind instead of Eigen's
// OpenMP threads (which spin in wait: docs/thermal.md, "Cost").
struct SymmetricProduct {
  const SparseMatrix& a;
  ThreadTeam& team;
  int threads;
  Eigen::Index rows() const { return a.rows(); }
  Eigen::Index cols() const { return a.cols(); }
  template <class V>
  Eigen::VectorXd operator*(const Eigen::MatrixBase<V>& p) const {
    const Eigen::Index n = a.cols();
    Eigen::VectorXd out(n);
    const int* outer = a.outerIndexPtr();
    const int* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    const int nt = n >= kParallelMinimum ? threads : 1;
    team.run(nt, [&](int t, int count) {
      for (Eigen::Index i = n * t / count; i < n * (t + 1) / count; ++i) {
        double sum = 0;
        for (int k = outer[i]; k < outer[i + 1]; ++k) sum += value[k] * p.coeff(inner[k]);
        out[i] = 0.0 + 1.0 * sum;  // Eigen's res += alpha * tmp into a zeroed result
      }
    });
    return out;
  }
};

}  // namespace

struct ThermalNetwork::Implicit {
  double inv_dt = -1;  // the matrix's 1 / dt (0: the steady one)
  SparseMatrix a;
  Eigen::DiagonalPreconditioner<double> jacobi;
};

// Solves (C inv_dt + L) dT = heat_inflow(T) by CG from dT = 0; the matrix is kept for the next
// call with the same inv_dt (sum_faces() drops it).
void ThermalNetwork::solve(const std::vector<double>& T, double inv_dt, std::vector<double>& dT) const {
  if (!implicit_ || implicit_->inv_dt != inv_dt) {
    implicit_ = std::make_unique<Implicit>();
    implicit_->inv_dt = inv_dt;
    implicit_->a = system_matrix(i_, j_, active_, capacity_, face_diagonal_, inv_dt);
    implicit_->jacobi.compute(implicit_->a);
  }
  std::vector<double> q;
  heat_inflow(T, q);
  const Eigen::Map<const Eigen::VectorXd> b(q.data(), static_cast<Eigen::Index>(q.size()));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  Eigen::Index iterations = std::max<Eigen::Index>(1000, 10 * b.size());
  double error = settings_.solver_tolerance;
  Eigen::internal::conjugate_gradient(SymmetricProduct{implicit_->a, team_, threads_}, b, x, implicit_->jacobi, iterations, error);
  if (!(error <= settings_.solver_tolerance))
    throw std::runtime_error("thermal: CG did not converge (" + std::to_string(iterations) +
                             " iterations, relative residual " + std::to_string(error) + ")");
  std::copy(x.data(), x.data() + x.size(), dT.begin());
}

void ThermalNetwork::implicit_step(std::vector<double>& T, double dt) const {
  scratch_.resize(T.size());
  solve(T, 1.0 / dt, scratch_);
  for (std::size_t e = 0; e < T.size(); ++e) T[e] += scratch_[e];
}

void ThermalNetwork::solve_steady(std::vector<double>& T) const {
  if (T.size() != size()) throw std::invalid_argument("thermal: temperatures do not match the network");
  if (std::none_of(face_diagonal_.begin(), face_diagonal_.end(), [](double g) { return g > 0; }))
    throw std::invalid_argument("thermal: a steady field needs a face with a temperature or convection condition");
  scratch_.resize(T.size());
  solve(T, 0.0, scratch_);
  for (std::size_t e = 0; e < T.size(); ++e) T[e] += scratch_[e];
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
