#pragma once
// The scene's probes (scene.hpp Probe) sampled from the particles at an output frame.
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/io/result_writer.hpp"
#include "mitralsph/sim/world.hpp"

namespace mitralsph {

// Shepard-normalised kernel interpolation over the fluid particles,
// f(x) = sum_j V_j f_j W(x - x_j) / sum_j V_j W(x - x_j), V_j = m_j / rho_j: exact for a
// uniform field even where the kernel is cut by a wall, the inlet or a body. `found` is false
// when no fluid particle lies within the kernel's support of x.
struct FluidSample {
  bool found = false;
  Real pressure = 0;
  Vec2 velocity = Vec2::Zero();
};

class ProbeSampler {
 public:
  // Bins the fluid particles of w once; the samples below read this frame's state.
  explicit ProbeSampler(const World& w);
  FluidSample at(const Vec2& x) const;
  // Flow rate through the segment from -> to, m^2/s: the integral of u . n ds, n the
  // segment's direction turned clockwise, by the midpoint rule on sub-segments of at most half
  // a particle spacing; stretches without fluid (inside walls or bodies) carry no flow.
  Real flowRate(const Vec2& from, const Vec2& to) const;

 private:
  const World& w_;
  CellList cells_;
};

// One ProbeSample per scene probe (in scene order); point probes without fluid around them
// read NaN.
std::vector<ProbeSample> sampleProbes(const World& w);

}  // namespace mitralsph
