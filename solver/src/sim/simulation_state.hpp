#pragma once
// The private state behind Simulation: the world, its scheme (ISPH, or the solid scheme for
// solid-only scenes), the output and the counters
// that decide when frames and checkpoints are due.
#include <memory>

#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/schemes/isph_scheme.hpp"
#include "mitralsph/schemes/solid_scheme.hpp"
#include "mitralsph/schemes/wcsph_scheme.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

class SimulationState {
 public:
  SimulationState(const Scene& scene, BuiltScene built)
      : world(scene, std::move(built)),
        scheme(world),
        solid(scene.fluid ? nullptr : std::make_unique<SolidScheme>(world)),
        wcsph(scene.fluid && scene.method.scheme == Method::Scheme::wcsph
                  ? std::make_unique<WcsphScheme>(world)
                  : nullptr) {}
  World world;
  IsphScheme scheme;
  std::unique_ptr<SolidScheme> solid;  // solid-only scenes: steps instead of `scheme`
  std::unique_ptr<WcsphScheme> wcsph;  // method.scheme "wcsph": steps instead of `scheme`
  std::unique_ptr<ResultWriter> writer;
  int next_frame = 0;  // index of the next frame to write
  Real dt0 = 0;        // the first step's size, for the collapse check
};

}  // namespace mitralsph
