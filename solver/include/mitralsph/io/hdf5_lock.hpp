#pragma once
// The one door to HDF5. Debian's libhdf5 is built thread-safe (one global lock per API call),
// but a frame is dozens of calls that must not interleave with a reader's, and the error stack
// we turn into exceptions is only ours while nobody else calls in. So every HDF5 call of the
// process, in io/ and anywhere else, runs while holding this process-wide recursive lock.
#include <mutex>

namespace mitralsph {

std::recursive_mutex& hdf5Mutex();

// Scoped hold of hdf5Mutex(). The first hold on a thread also turns off HDF5's automatic error
// printing for that thread (HDF5 keeps one error stack per thread), so failures reach callers
// as exceptions carrying HDF5's message instead of text on stderr.
class Hdf5Lock {
 public:
  Hdf5Lock();
  Hdf5Lock(const Hdf5Lock&) = delete;
  Hdf5Lock& operator=(const Hdf5Lock&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

}  // namespace mitralsph
