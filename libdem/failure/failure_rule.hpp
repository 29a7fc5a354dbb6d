// Which failure rule an engine applies once an element's hydrostatic stress reaches sigma_f_mu
// (eq. 14), chosen by the scenario's `failure.rule`:
//  - paper: the paper's (section 4.5): an element whose own hydrostatic stress reaches sigma_f_mu
//    breaks the tensile half of its bonds (eq. 15) at once;
//  - softening: that half enters a softening law that dissipates the material's fracture energy
//    G_f per crack area (failure/softening.hpp);
//  - nonlocal: the paper's, on the element's equivalent stress averaged over the elements of its
//    phase within a radius l [m] (failure/nonlocal_stress.hpp).
#pragma once

#include <cstdint>

namespace dem {

enum class FailureRule : std::uint8_t { paper = 0, softening = 1, nonlocal = 2 };
inline constexpr const char* kFailureRuleNames[] = {"paper", "softening", "nonlocal"};  // by value, as in scenarios
inline constexpr unsigned kFailureRuleCount = 3;

}  // namespace dem
