#pragma once
// The private state behind Simulation: the world, its scheme (ISPH, WCSPH, or the solid scheme
// for solid-only scenes), the output and the counters that decide when frames and checkpoints
// are due.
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
        isph(scene.fluid && scene.method.scheme == Method::Scheme::isph
                 ? std::make_unique<IsphScheme>(world)
                 : nullptr),
        solid(scene.fluid ? nullptr : std::make_unique<SolidScheme>(world)),
        wcsph(scene.fluid && scene.method.scheme == Method::Scheme::wcsph
                  ? std::make_unique<WcsphScheme>(world)
                  : nullptr) {}
  World world;
  // Exactly one of the three steps the world.
  std::unique_ptr<IsphScheme> isph;    // the paper's projection (method.scheme "isph")
  std::unique_ptr<SolidScheme> solid;  // solid-only scenes ("fluid": null)
  std::unique_ptr<WcsphScheme> wcsph;  // method.scheme "wcsph"
  // The elastic bodies' sub-stepper of the fluid scheme; null without elastic bodies in a fluid.
  const SolidSubstepper* substepper() const {
    return isph ? isph->solid() : wcsph ? wcsph->solid() : nullptr;
  }
  std::unique_ptr<ResultWriter> writer;
  int next_frame = 0;  // index of the next frame to write
  Real dt0 = 0;        // the first step's size, for the collapse check
};

}  // namespace mitralsph
