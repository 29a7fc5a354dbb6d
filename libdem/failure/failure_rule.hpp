// Which failure rule an engine applies (eq. 14's criterion, eq. 15's half of the bonds), chosen by
// the scenario's `failure.rule`:
//  - paper: the paper's (section 4.5): an element whose own hydrostatic stress reaches sigma_f_mu
//    breaks the tensile half of its bonds (eq. 15) at once;
//  - nonlocal: the same, on the element's equivalent stress averaged over the elements of its phase
//    within a radius l [m] (failure/nonlocal_stress.hpp).
#pragma once

#include <cstdint>

namespace dem {

enum class FailureRule : std::uint8_t { paper = 0, nonlocal = 1 };
inline constexpr const char* kFailureRuleNames[] = {"paper", "nonlocal"};  // by value, as in scenarios
inline constexpr unsigned kFailureRuleCount = 2;

}  // namespace dem
