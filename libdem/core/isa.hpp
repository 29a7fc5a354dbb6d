// The instruction sets the engine's hot loops (the bond pass, the integrator's loops) are
// compiled for, the one this process runs, and the one place that makes a loop's copies.
//
// On x86-64 each hot loop is compiled three times (x86-64, x86-64-v3 with AVX2, x86-64-v4 with
// AVX-512) and the widest the CPU has runs; elsewhere (aarch64, ...) there is one portable copy,
// `baseline`. Every copy gives the same bits: IEEE operations in one fixed order and no
// contraction (-ffp-contract=off), the wider ones in fewer instructions.
#pragma once

#include <cstddef>

namespace dem {

enum class Isa { baseline, x86_64_v3, x86_64_v4 };

bool isa_available(Isa isa);
Isa widest_isa();
const char* isa_name(Isa isa);
// What the hot loops run: the widest the CPU has, unless the environment variable THERMODEM_ISA
// names one ("x86-64-v4", "x86-64-v3", "x86-64"; "baseline" anywhere), say where the wide copy
// lowers the clock. Read once per process; throws, naming the variable, the value and the
// choices, for another value or an instruction set this CPU lacks.
Isa chosen_isa();
// THERMODEM_ISA's value (null: unset) as chosen_isa() reads it.
Isa isa_from_setting(const char* value);

// IsaCopies<Kernel, Arrays>::pick(isa): Kernel::run(const Arrays&, begin, end), compiled for
// `isa`. Kernel::run must be always_inline (with everything it calls), so that each copy is
// compiled whole for its instruction set.
template <class Kernel, class Arrays>
struct IsaCopies {
  using Range = void (*)(const Arrays&, std::ptrdiff_t, std::ptrdiff_t);

  static void baseline(const Arrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) { Kernel::run(a, begin, end); }
#if defined(__x86_64__)
  __attribute__((target("arch=x86-64-v3"))) static void v3(const Arrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    Kernel::run(a, begin, end);
  }
  __attribute__((target("arch=x86-64-v4"))) static void v4(const Arrays& a, std::ptrdiff_t begin, std::ptrdiff_t end) {
    Kernel::run(a, begin, end);
  }
#endif

  static Range pick(Isa isa) {
#if defined(__x86_64__)
    if (isa == Isa::x86_64_v4) return v4;
    if (isa == Isa::x86_64_v3) return v3;
#endif
    (void)isa;
    return baseline;
  }
};

}  // namespace dem
