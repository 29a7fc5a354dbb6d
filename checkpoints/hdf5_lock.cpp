#include "thermodem/checkpoints/hdf5_lock.hpp"

namespace dem {

std::recursive_mutex& hdf5_library_mutex() {
  static std::recursive_mutex m;
  return m;
}

}  // namespace dem
