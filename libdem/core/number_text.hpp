// A number as the shortest text that reads back as the same double ("0.05", "1000", "1e-09",
// "inf"): the scenario reader's messages and key table, the stepper settings' defaults, the
// FMU's start, min and max attributes.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace dem {

inline std::string shortest_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(v);
}

}  // namespace dem
