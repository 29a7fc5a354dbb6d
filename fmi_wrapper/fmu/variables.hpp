// The FMU's one variable table: the FMI 2 and FMI 3 modelDescription.xml are generated from
// it (generator/), and the FMU's get/set functions dispatch on it, so names, value
// references, causality, variability, units and start values cannot drift apart. Its outputs
// are the stepper's output table (libdem/stepper/stepper_outputs.hpp) with a value reference
// each.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::fmu {

enum class Type { real, integer, string };  // FMI 2 Real/Integer/String, FMI 3 Float64/Int32/String
enum class Causality { parameter, input, output };
enum class Variability { fixed, discrete, continuous };
enum class Initial { none, exact, calculated };  // none: the attribute is omitted

// Value references (stable: a serialized state or a master's configuration refers to them).
namespace vr {
inline constexpr std::uint32_t T = 1, eps_xx_imposed = 2, eps_yy_imposed = 3, eps_zz_imposed = 4, T_inf = 5, h = 6;
// 14 is not used (it named relax_kinetic_ratio, a parameter the FMU does not have): never reuse it.
inline constexpr std::uint32_t scenario = 10, boundary = 11, seed = 12, max_dT_per_iteration = 13,
                               relax_max_iterations = 15, threads = 16, relaxation = 17,
                               relax_sigma_tolerance = 18, relax_eps_tolerance = 19;
inline constexpr std::uint32_t sigma_xx = 20, sigma_yy = 21, sigma_zz = 22, eps_xx = 23, eps_yy = 24, eps_zz = 25,
                               broken_bonds = 26, bonds = 27, damage = 28, T_sample = 29, iterations = 30,
                               crack_area_density = 31, softening_bonds = 32, cracking_kinetic_ratio = 33,
                               T_mean = 34, T_min = 35, T_max = 36, T_face_mean = 37,
                               dissipated_crack_area_density = 38;
// Each face's own surroundings (thermal mode, dem::FaceInputs): T_inf_<face> is T_inf_face + f,
// h_<face> is h_face + f, f the face in dem::Face's order (x_minus 0, x_plus, y_minus, y_plus,
// z_minus, z_plus 5): T_inf_x_minus 40 ... T_inf_z_plus 45, h_x_minus 46 ... h_z_plus 51.
inline constexpr std::uint32_t T_inf_face = 40, h_face = 46;
}  // namespace vr
// A face's own input: its face (dem::Face's order) and whether it is the face's h (else T_inf).
struct FaceInputRef {
  int face;
  bool h;
};
std::optional<FaceInputRef> face_input(std::uint32_t vr);  // nullopt for another reference

struct Variable {
  std::uint32_t vr;
  const char* name;
  Causality causality;
  Variability variability;
  Initial initial;
  Type type;
  const char* unit;   // "" for none (integers and strings)
  std::string start;  // "" for none (calculated outputs); the value as written in the XML
  const char* description;
  // The declared range (modelDescription.xml's min and max), "" for none: the stepper settings'
  // (stepper/stepper_settings.hpp), which the set functions enforce.
  std::string min = {}, max = {};
};

const std::vector<Variable>& variables();
const Variable* find_variable(std::uint32_t vr);  // nullptr for an unknown reference

// Units the table uses, with their SI base-unit exponents (kg, m, s, K) for UnitDefinitions.
struct UnitDefinition {
  const char* name;
  int kg, m, s, K;
};
const std::vector<UnitDefinition>& units();

// Log categories the FMU declares and uses.
const std::vector<std::string>& log_categories();

// The FMI 2 GUID / FMI 3 instantiationToken: a hash of the table and the code version, so an
// FMU and its modelDescription.xml must come from the same build.
std::string instantiation_token();

inline constexpr const char* kModelIdentifier = "thermodem";
inline constexpr const char* kModelName = "thermodem";
// The default experiment: the bundled default cooling (723.15 K -> 293.15 K over 8600 s).
inline constexpr double kDefaultStart = 0, kDefaultStop = 8600, kDefaultStep = 100;

}  // namespace thermodem::fmu
