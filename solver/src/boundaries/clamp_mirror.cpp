#include "mitralsph/boundaries/clamp_mirror.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace mitralsph {

namespace {

struct Candidate {
  Real distance;  // from x to the face
  Vec2 image;
};

std::vector<Candidate> faceImages(const Shape& clamp, const Vec2& x) {
  std::vector<Candidate> c;
  switch (clamp.type) {
    case Shape::Type::rectangle:
      c.push_back({x.x() - clamp.min.x(), {2 * clamp.min.x() - x.x(), x.y()}});
      c.push_back({clamp.max.x() - x.x(), {2 * clamp.max.x() - x.x(), x.y()}});
      c.push_back({x.y() - clamp.min.y(), {x.x(), 2 * clamp.min.y() - x.y()}});
      c.push_back({clamp.max.y() - x.y(), {x.x(), 2 * clamp.max.y() - x.y()}});
      break;
    case Shape::Type::circle: {
      const Vec2 d = x - clamp.center;
      const Real r = d.norm();
      if (r > 0) c.push_back({clamp.radius - r, clamp.center + (2 * clamp.radius - r) / r * d});
      break;
    }
    case Shape::Type::polygon: {
      const std::size_t n = clamp.points.size();
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& a = clamp.points[k];
        const Vec2 ab = clamp.points[(k + 1) % n] - a;
        const Real len2 = ab.squaredNorm();
        if (len2 == 0) continue;
        const Real s = (x - a).dot(ab) / len2;
        if (s < 0 || s > 1) continue;
        const Vec2 foot = a + s * ab;
        c.push_back({(x - foot).norm(), 2 * foot - x});
      }
      break;
    }
  }
  return c;
}

}  // namespace

std::optional<Vec2> clampMirrorPoint(const Shape& clamp, const Shape& body, const Vec2& x) {
  std::optional<Vec2> best;
  Real best_distance = std::numeric_limits<Real>::infinity();
  for (const Candidate& c : faceImages(clamp, x)) {
    if (c.distance < 0 || c.distance >= best_distance) continue;
    if (!body.contains(c.image) || clamp.contains(c.image)) continue;
    best = c.image, best_distance = c.distance;
  }
  return best;
}

}  // namespace mitralsph
