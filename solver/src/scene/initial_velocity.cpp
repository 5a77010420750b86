#include <numbers>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

Vec2 InitialVelocity::at(const Vec2& x, const Domain& domain) const {
  switch (type) {
    case Type::rest:
      return Vec2::Zero();
    case Type::uniform:
      return value;
    case Type::taylor_green: {
      // Validation requires a square box, so one L serves both axes.
      const Real k = 2 * std::numbers::pi / domain.length;
      const Real U = amplitude;
      return {-U * std::cos(k * x.x()) * std::sin(k * x.y()),
              U * std::sin(k * x.x()) * std::cos(k * x.y())};
    }
  }
  return Vec2::Zero();
}

}  // namespace mitralsph
