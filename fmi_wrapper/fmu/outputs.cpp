#include "fmu/outputs.hpp"

#include <stdexcept>
#include <string>

namespace thermodem::fmu {

std::optional<OutputValue> output_value(std::uint32_t r, const dem::StepperOutputs& o) {
  const Variable* v = find_variable(r);
  if (!v || v->causality != Causality::output) return std::nullopt;
  OutputValue out;
  out.type = v->type;  // the table's type says which field holds the value
  switch (r) {
    case vr::sigma_xx: out.real = o.sigma_Pa[0]; break;
    case vr::sigma_yy: out.real = o.sigma_Pa[1]; break;
    case vr::sigma_zz: out.real = o.sigma_Pa[2]; break;
    case vr::eps_xx: out.real = o.eps[0]; break;
    case vr::eps_yy: out.real = o.eps[1]; break;
    case vr::eps_zz: out.real = o.eps[2]; break;
    case vr::damage:
      out.real = o.bonds ? static_cast<double>(o.broken_bonds) / static_cast<double>(o.bonds) : 0.0;
      break;
    case vr::crack_area_density: out.real = o.crack_area_density_per_m; break;
    case vr::T_sample: out.real = o.T_K; break;
    case vr::broken_bonds: out.integer = o.broken_bonds; break;
    case vr::bonds: out.integer = o.bonds; break;
    case vr::iterations: out.integer = o.iteration; break;
    default: throw std::logic_error(std::string("output variable ") + v->name + " has no value in output_value()");
  }
  return out;
}

}  // namespace thermodem::fmu
