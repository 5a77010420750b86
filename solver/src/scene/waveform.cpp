// Waveform: value(t) = mean + amplitude * f(t) (api/scene.schema.json, "waveform").
#include <cmath>
#include <numbers>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

Real Waveform::factor(Real t) const {
  switch (shape) {
    case Shape::constant:
      return 1.0;
    case Shape::sine:
      return std::sin(2.0 * std::numbers::pi * t / period);
    case Shape::ramp:
      // A smooth start: 0 before t = 0, half a cosine up to t = T, 1 after.
      if (t <= 0.0) return 0.0;
      if (t >= period) return 1.0;
      return 0.5 * (1.0 - std::cos(std::numbers::pi * t / period));
  }
  return 1.0;
}

// |f| <= 1 for every shape, so |mean + a f| <= |mean| + |a|.
Real Waveform::maxMagnitude() const {
  return mean.norm() + amplitude.norm();
}

}  // namespace mitralsph
