#include "mitralsph/io/hdf5_lock.hpp"

#include <hdf5.h>

namespace mitralsph {

std::recursive_mutex& hdf5Mutex() {
  static std::recursive_mutex m;
  return m;
}

Hdf5Lock::Hdf5Lock() : lock_(hdf5Mutex()) {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

}  // namespace mitralsph
