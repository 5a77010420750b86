#include "mitralsph/sim/world.hpp"

namespace mitralsph {

World::World(const Scene& s, BuiltScene built)
    : scene(s),
      disc(built.disc),
      kernel(makeKernel(s.method.kernel, built.disc.h)),
      images(s.domain, 2 * built.disc.h),
      open(std::move(built.open)),
      ps(std::move(built.particles)),
      next_id(built.next_id) {}

void World::rebuildNeighbourhood() {
  ps.dropImages();
  const Real support = 2 * disc.h;
  const bool reorder = step % kReorderInterval == 0;
  if (reorder) ps.permute(cellOrder(ps.x, ps.n_real, support));
  // The layout is unchanged when no particle was added, removed or moved in the arrays:
  // a cheap signature of the id sequence detects exchanges at open boundaries.
  ParticleId sig = ps.n_real;
  for (Index i = 0; i < ps.n_real; i += 97) sig = sig * 31 + ps.id[i];
  layout_unchanged = !reorder && sig == layout_signature_;
  layout_signature_ = sig;
  images.build(ps);
  buildNeighborList(ps.x, ps.n_real, ps.size(), kernel, cells, nl);
}

}  // namespace mitralsph
