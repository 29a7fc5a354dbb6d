// Samples, materials and measurements the conduction tests share (thermal/conduction.hpp).
#pragma once

#include "support/lattice.hpp"
#include "thermodem/builder/inclusions.hpp"
#include "thermodem/builder/sample_builder.hpp"
#include "thermodem/thermal/conduction.hpp"

#include <map>
#include <vector>

namespace dem::testing {

// The glass of scenarios/materials/glass.yaml: k 1.0 W/(m K), c_p 840 J/(kg K), 2570 kg/m^3.
inline Material conducting_glass() {
  Material m = glass();
  m.conductivity_W_per_m_K = 1.0;
  m.specific_heat_J_per_kg_K = 840;
  return m;
}

// The alumina of scenarios/materials/alumina.yaml: k 30 W/(m K), c_p 880 J/(kg K), 3970 kg/m^3.
inline Material conducting_alumina() {
  Material m = glass();
  m.name = "alumina";
  m.E_mu_Pa *= 4.7;
  m.alpha_mu_per_K = 7.6e-6;
  m.density_kg_per_m3 = 3970;
  m.conductivity_W_per_m_K = 30;
  m.specific_heat_J_per_kg_K = 880;
  return m;
}

inline constexpr double kCubeSide_m = 1.0e-3;  // packed_millimetre_cube()'s side

// A packed 1 mm cube of `elements` elements (the periodic packing cut along the faces), built
// once per count per test process.
inline const SampleGeometry& packed_millimetre_cube(std::size_t elements) {
  static std::map<std::size_t, SampleGeometry> built;
  auto it = built.find(elements);
  if (it == built.end()) {
    PackingSpec spec;
    spec.elements = elements;
    spec.box_side_m = kCubeSide_m;
    spec.solid_fraction = 0.58;
    spec.seed = 11;
    it = built.emplace(elements, build_sample(spec)).first;
  }
  return it->second;
}

inline Engine thermal_engine(const SampleGeometry& g, std::vector<Material> materials, int threads = 1) {
  EngineSettings s;
  s.threads = threads;
  return Engine(g, std::move(materials), s);
}

// The temperatures held_along_x() holds the x faces at by default, for steady_conductivity_x().
inline constexpr double kHeldLow_K = 300, kHeldHigh_K = 310;

// x- held at T_low, x+ at T_high, the other faces adiabatic.
inline ThermalSettings held_along_x(double T_low = kHeldLow_K, double T_high = kHeldHigh_K) {
  ThermalSettings s;
  s.faces[0] = {FaceCondition::temperature, T_low, 0, 0};
  s.faces[1] = {FaceCondition::temperature, T_high, 0, 0};
  return s;
}

// The steady conductivity along x of a cube of side L whose network holds its x faces at
// kHeldLow_K and kHeldHigh_K (held_along_x()): the heat in through x+, over L^2 DT / L.
inline double steady_conductivity_x(const ThermalNetwork& net, double side_m) {
  std::vector<double> T(net.size(), 0.5 * (kHeldLow_K + kHeldHigh_K));
  net.solve_steady(T);
  return net.face_heat_rate(Face::x_plus, T) / (side_m * (kHeldHigh_K - kHeldLow_K));
}

}  // namespace dem::testing
