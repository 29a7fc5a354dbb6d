#include "thermodem/checkpoints/checkpoint_fields.hpp"

namespace dem::checkpoint_fields {

namespace {

std::string at(const char* path, std::size_t k) { return std::string(path) + "[" + std::to_string(k) + "]"; }

}  // namespace

std::string find_inconsistency(const Checkpoint& c) {
  const EngineState& s = c.engine;
  const std::size_t n = s.elements.size(), nb = s.bonds.size(), nm = s.materials.size();
  for (std::size_t e = 0; e < n; ++e) {
    if (s.elements.phase[e] >= nm)
      return at("/elements/phase", e) + " = " + std::to_string(s.elements.phase[e]) +
             " has no material (" + std::to_string(nm) + " in /materials)";
    if (s.elements.fixed[e] > (kFixX | kFixY | kFixZ))
      return at("/elements/fixed", e) + " = " + std::to_string(s.elements.fixed[e]) + " is not a DofMask";
  }
  for (std::size_t b = 0; b < nb; ++b) {
    const BondState& B = s.bonds;
    if (!(B.i[b] < B.j[b] && B.j[b] < n))
      return "/bonds/i, j" + std::string("[") + std::to_string(b) + "] = (" + std::to_string(B.i[b]) +
             ", " + std::to_string(B.j[b]) + ") must satisfy i < j < N = " + std::to_string(n);
    if (B.material[b] >= nm) return at("/bonds/material", b) + " is not a material index";
    if (B.type[b] > static_cast<std::uint8_t>(BondType::interface))
      return at("/bonds/type", b) + " = " + std::to_string(B.type[b]) + " is not a bond type (0..2)";
    if (B.broken[b] > 1) return at("/bonds/broken", b) + " must be 0 or 1";
  }
  if (!s.temperature_field_K.empty() && s.temperature_field_K.size() != n)
    return "/engine/temperature_field_K has " + std::to_string(s.temperature_field_K.size()) +
           " rows, expected 0 (uniform) or N = " + std::to_string(n);
  for (int f = 0; f < kFaceCount; ++f)
    for (Index e : s.faces[static_cast<std::size_t>(f)])
      if (e >= n)
        return std::string("/faces/") + kFaceNames[f] + " names element " + std::to_string(e) +
               ", not < N = " + std::to_string(n);
  for (std::size_t k = 0; k < s.break_log.size(); ++k)
    if (s.break_log[k].element >= n || s.break_log[k].bond >= nb)
      return at("/failure/element", k) + " or " + at("/failure/bond", k) + " is out of range";
  for (std::size_t k = 0; k < s.bonds.softening.size(); ++k) {
    const SofteningBond& e = s.bonds.softening[k];
    if (e.bond >= nb || s.bonds.broken[e.bond] || (k > 0 && s.bonds.softening[k - 1].bond >= e.bond))
      return at("/failure/softening_bond", k) + " = " + std::to_string(e.bond) +
             " is not an intact bond in ascending order";
    if (e.element >= n) return at("/failure/softening_element", k) + " is out of range";
  }
  return {};
}

}  // namespace dem::checkpoint_fields
