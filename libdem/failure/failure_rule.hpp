// Which failure rule an engine applies once an element's hydrostatic stress reaches sigma_f_mu
// (eq. 14), chosen by the scenario's `failure.rule`:
//  - paper: the paper's (section 4.5): the tensile half of the element's bonds (eq. 15) breaks at
//    once;
//  - softening: that half enters a softening law that dissipates the material's fracture energy
//    G_f per crack area (failure/softening.hpp).
#pragma once

#include <cstdint>

namespace dem {

enum class FailureRule : std::uint8_t { paper = 0, softening = 1 };
inline constexpr const char* kFailureRuleNames[] = {"paper", "softening"};  // by value, as in scenarios
inline constexpr unsigned kFailureRuleCount = 2;

}  // namespace dem
