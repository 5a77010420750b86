#include "mitralsph/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace mitralsph {

World::World(const Scene& s, BuiltScene built)
    : scene(s),
      disc(built.disc),
      kernel(makeKernel(s.method.kernel, built.disc.h)),
      images(s.domain, 2 * built.disc.h),
      open(std::move(built.open)),
      ps(std::move(built.particles)),
      next_id(built.next_id) {
  initSolidState();
}

void World::initSolidState() {
  const Index n = ps.n_real;
  const bool any =
      std::any_of(ps.kind.begin(), ps.kind.begin() + n, [](Kind k) { return k == Kind::elastic; });
  if (!any) return;
  solid.S.assign(n, Stress4{});
  solid.x0.assign(ps.x.begin(), ps.x.begin() + n);
  solid.clamped.assign(n, 0);
  solid.column.assign(n, -1);
  solid.v_end.assign(ps.v.begin(), ps.v.begin() + n);
  solid.density_offset.assign(n, 0);  // set by the scheme's first step (needs neighbours)
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic) continue;
    const Body& b = scene.bodies[ps.body[i]];
    solid.clamped[i] = b.clamp && b.clamp->contains(ps.x[i]);
    // Columns run across the body's long axis, one per lattice position along it.
    Vec2 lo, hi;
    b.shape.bounds(lo, hi);
    const Real dxb = bodySpacing(scene, b);
    const int axis = hi.y() - lo.y() > hi.x() - lo.x() ? 1 : 0;
    solid.column[i] = static_cast<int>(std::floor((ps.x[i][axis] - lo[axis]) / dxb));
  }
}

void World::rebuildNeighbourhood() {
  ps.dropImages();
  const Real support = 2 * disc.h;
  const bool reorder = step % kReorderInterval == 0;
  if (reorder) {
    const std::vector<Index> order = cellOrder(ps.x, ps.n_real, support);
    ps.permute(order);
    solid.permute(order);
  }
  // The layout is unchanged when no particle was added, removed or moved in the arrays:
  // a cheap signature of the id sequence detects exchanges at open boundaries.
  // (Unsigned: the signature wraps around, which a signed product may not.)
  std::uint64_t sig = static_cast<std::uint64_t>(ps.n_real);
  for (Index i = 0; i < ps.n_real; i += 97) sig = sig * 31 + static_cast<std::uint64_t>(ps.id[i]);
  layout_unchanged = !reorder && sig == layout_signature_;
  layout_signature_ = sig;
  images.build(ps);
  buildNeighborList(ps.x, ps.n_real, ps.size(), kernel, cells, nl);
}

}  // namespace mitralsph
