// What the FMI 2.0 and FMI 3.0 entry points share. Wrapper is a version's instance (what its
// Instantiate hands out: the master's callbacks and `std::unique_ptr<Instance> core`); a pointer
// from the master is looked up among the live ones before it is used.
#pragma once

#include "fmu/address_set.hpp"
#include "fmu/instance.hpp"

#include <exception>
#include <string>
#include <type_traits>

namespace thermodem::fmu {

template <class Wrapper>
struct EntryPoints {
  // The instances Instantiate handed out and FreeInstance has not freed.
  using Live = AddressSet<Wrapper>;

  // Runs `body` on the instance behind c, as body(instance) or, when it takes the entry point's
  // name too (fn: `__func__` of the entry point, for its messages), body(instance, fn). An
  // unknown c (null, freed or foreign: the reason on stderr, as it has no logger) or an
  // exception escaping `body` (the reason to the instance's logger) is an error.
  template <class F>
  static Status call(void* c, const char* fn, F&& body) {
    if (!Live::contains(c)) {
      report_unknown_instance(fn, c);
      return Status::error;
    }
    Instance& in = *static_cast<Wrapper*>(c)->core;
    try {
      if constexpr (std::is_invocable_v<F, Instance&, const char*>)
        return body(in, fn);
      else
        return body(in);
    } catch (const std::exception& e) {
      return in.error(fn, std::string("internal error: ") + e.what());
    } catch (...) {
      return in.error(fn, "internal error");
    }
  }

  // Frees an instance Instantiate handed out; null is nothing to free, any other unknown
  // pointer is refused with the reason on stderr.
  static void free(void* c, const char* fn) {
    if (!c) return;
    if (!Live::remove(c)) {
      report_unknown_instance(fn, c);
      return;
    }
    delete static_cast<Wrapper*>(c);
  }
};

}  // namespace thermodem::fmu
