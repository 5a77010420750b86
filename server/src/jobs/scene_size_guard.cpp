#include "jobs/scene_size_guard.hpp"

#include <cstdio>

#include "jobs/errors.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph::server::jobs {

namespace {
// Wall, mirror and buffer layers outside the domain on each side, in spacings (walls are
// three layers thick; open boundaries keep a few buffer rows).
constexpr double kOuterLayers = 8;
constexpr double kBoundFactor = 4;
}  // namespace

double latticeParticleBound(const Scene& scene) {
  const double dx = scene.resolution.dx;
  if (!(dx > 0)) return 0;
  double n =
      (scene.domain.length / dx + 2 * kOuterLayers) * (scene.domain.height / dx + 2 * kOuterLayers);
  for (const auto& body : scene.bodies) {
    const double bdx = body.dx.value_or(dx);
    if (!(bdx > 0)) continue;
    for (const Shape* shape : {&body.shape, body.clamp ? &*body.clamp : nullptr}) {
      if (!shape) continue;
      Vec2 lo, hi;
      shape->bounds(lo, hi);
      n += ((hi.x() - lo.x()) / bdx + 2) * ((hi.y() - lo.y()) / bdx + 2);
    }
  }
  return n;
}

void refuseHugeLattice(const Scene& scene, double max_mb, const std::string& prefix) {
  const double bound = latticeParticleBound(scene);
  const double mb = bound * kBytesPerParticleEstimate / (1024.0 * 1024.0);
  if (mb <= kBoundFactor * max_mb) return;
  char detail[320];
  std::snprintf(detail, sizeof detail,
                "The scene's lattices hold up to %.3g particles (about %.3g MiB), far more "
                "than the %.0f MiB allowed; use a coarser resolution.dx (or body dx).",
                bound, mb, max_mb);
  throw ServiceError(ErrorKind::over_memory_cap, detail,
                     {{prefix + "/resolution/dx", "", "memory_cap", detail}},
                     {{"memory_mb", mb}, {"max_memory_mb", max_mb}});
}

}  // namespace mitralsph::server::jobs
