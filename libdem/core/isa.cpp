#include "thermodem/core/isa.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dem {

#if defined(__x86_64__)
// clang before 16 (the sanitizer and fuzz builds use Debian's clang 14) knows no level names
// in __builtin_cpu_supports: there the levels are tested by their AVX features (every CPU with
// these also has the rest of its level: F16C, LZCNT, MOVBE, XSAVE).
#if defined(__clang__) && __clang_major__ < 16
#define THERMODEM_CPU_V3                                                                             \
  (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") && \
   __builtin_cpu_supports("bmi2"))
#define THERMODEM_CPU_V4                                                                                      \
  (THERMODEM_CPU_V3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&             \
   __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
#else
#define THERMODEM_CPU_V3 __builtin_cpu_supports("x86-64-v3")
#define THERMODEM_CPU_V4 __builtin_cpu_supports("x86-64-v4")
#endif
#else
// One portable copy of each loop (core/isa.hpp): no wider set to run.
#define THERMODEM_CPU_V3 false
#define THERMODEM_CPU_V4 false
#endif

bool isa_available(Isa isa) {
  switch (isa) {
    case Isa::x86_64_v4: return THERMODEM_CPU_V4;
    case Isa::x86_64_v3: return THERMODEM_CPU_V3;
    case Isa::baseline: return true;
  }
  return false;
}

Isa widest_isa() {
  static const Isa widest = isa_available(Isa::x86_64_v4)   ? Isa::x86_64_v4
                            : isa_available(Isa::x86_64_v3) ? Isa::x86_64_v3
                                                            : Isa::baseline;
  return widest;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::x86_64_v4: return "x86-64-v4 (AVX-512)";
    case Isa::x86_64_v3: return "x86-64-v3 (AVX2)";
#if defined(__x86_64__)
    case Isa::baseline: return "x86-64 (SSE2)";
#else
    case Isa::baseline: return "baseline (portable loops)";
#endif
  }
  return "?";
}

Isa isa_from_setting(const char* value) {
  if (value == nullptr || *value == '\0') return widest_isa();
  const std::string v(value);
  const Isa isa = v == "x86-64-v4"                      ? Isa::x86_64_v4
                  : v == "x86-64-v3"                    ? Isa::x86_64_v3
                  : v == "x86-64" || v == "baseline"    ? Isa::baseline
                                                        : throw std::invalid_argument(
                                                            "environment variable THERMODEM_ISA is '" + v +
                                                            "'; expected x86-64-v4, x86-64-v3, x86-64 or baseline");
  if (!isa_available(isa))
    throw std::invalid_argument("environment variable THERMODEM_ISA is '" + v + "', but this CPU lacks " +
                                isa_name(isa) + "; its widest is " + isa_name(widest_isa()));
  return isa;
}

Isa chosen_isa() {
  static const Isa chosen = isa_from_setting(std::getenv("THERMODEM_ISA"));
  return chosen;
}

}  // namespace dem
