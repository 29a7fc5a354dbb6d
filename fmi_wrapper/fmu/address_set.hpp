// The addresses of one kind of object the FMU handed out to the master (its instances, its FMU
// states), for the whole process. A pointer from the master is looked up here before it is
// dereferenced, so that a null, freed or foreign pointer is refused instead of crashing the
// master's process. Tag names the kind: AddressSet<A> and AddressSet<B> are separate sets.
#pragma once

#include <cstdio>
#include <mutex>
#include <unordered_set>

namespace thermodem::fmu {

template <class Tag>
class AddressSet {
 public:
  static void add(const void* p) {
    if (gone()) return;
    Set& s = set();
    const std::lock_guard<std::mutex> lock(s.mutex);
    s.addresses.insert(p);
  }
  // Whether p was in the set (and is no longer).
  static bool remove(const void* p) {
    if (gone()) return false;
    Set& s = set();
    const std::lock_guard<std::mutex> lock(s.mutex);
    return s.addresses.erase(p) != 0;
  }
  // Whether p is in the set (p is not dereferenced).
  static bool contains(const void* p) {
    if (gone()) return false;
    Set& s = set();
    const std::lock_guard<std::mutex> lock(s.mutex);
    return s.addresses.count(p) != 0;
  }

 private:
  struct Set {
    std::mutex mutex;
    std::unordered_set<const void*> addresses;
    ~Set() { gone() = true; }
  };
  // Destroyed when the FMU library is unloaded (dlclose) or the process exits, so that nothing
  // of it outlives the library (a set made with `new` and never freed was a leak of every
  // master that unloads the FMU). A call that comes after it was destroyed (a master freeing an
  // instance from its own static destructors) finds `gone` set, a plain flag that has no
  // destructor, and is refused as a call with an unknown pointer: no crash, no use of the set.
  static Set& set() {
    static Set s;
    return s;
  }
  static bool& gone() {
    static bool g = false;
    return g;
  }
};

// A call with an instance pointer the FMU did not hand out (or has freed) has no logger to
// reach (the logger belongs to the instance): the reason goes to stderr.
inline void report_unknown_instance(const char* fn, const void* p) {
  std::fprintf(stderr,
               "thermodem FMU: %s: %p is not a live instance of this FMU (%s); the call was refused\n", fn, p,
               p ? "freed, or a pointer this FMU did not hand out" : "null");
}

}  // namespace thermodem::fmu
