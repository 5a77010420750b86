#pragma once
// Resizing of per-step arrays whose length changes a little from step to step (neighbour
// pairs, pressure-matrix entries): std::vector doubles its capacity when it outgrows it, which
// left these arrays holding up to twice what they use (the neighbour list at 1.9 KB per
// particle for 1.0 KB of pairs). They grow to the need plus an eighth instead.
#include <vector>

namespace mitralsph {

template <class V>
void growTo(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 8);
  v.resize(n);
}

}  // namespace mitralsph
