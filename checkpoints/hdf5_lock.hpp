// The lock every HDF5 call of this library holds. An HDF5 built without thread safety (its
// --enable-threadsafe; Debian 12's libhdf5-103 has it, other builds may not) must not be
// entered from two threads at once, and FMU instances read their samples from whatever
// threads a master instantiates them on. Code outside this library that calls HDF5 itself
// can hold the lock around its calls. Recursive: an entry point may call another.
#pragma once

#include <mutex>

namespace dem {

std::recursive_mutex& hdf5_library_mutex();

}  // namespace dem
