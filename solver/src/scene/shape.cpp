// Shape geometry: containment, signed distance, outward normal and bounds for the
// rectangle, circle and polygon shapes of api/scene.schema.json.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mitralsph/scene/scene.hpp"

namespace mitralsph {
namespace {

struct Nearest {
  Real distance = std::numeric_limits<Real>::infinity();
  Vec2 point = Vec2::Zero();  // nearest boundary point
  std::size_t edge = 0;       // polygon edge (points[edge] -> points[edge + 1])
};

Nearest nearestOnPolygon(const std::vector<Vec2>& pts, const Vec2& p) {
  Nearest best;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[(i + 1) % n];
    const Vec2 ab = b - a;
    const Real len2 = ab.squaredNorm();
    const Real s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, Real(0), Real(1)) : 0.0;
    const Vec2 q = a + s * ab;
    const Real d = (p - q).norm();
    if (d < best.distance) best = {d, q, i};
  }
  return best;
}

// Even-odd crossing test; the validator refuses self-intersecting polygons, so this agrees
// with the winding rule for every polygon that reaches the solver.
bool insidePolygon(const std::vector<Vec2>& pts, const Vec2& p) {
  bool inside = false;
  const std::size_t n = pts.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const Real x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

Real signedArea(const std::vector<Vec2>& pts) {
  Real twice = 0.0;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

// Outward unit normal of a polygon edge, for either orientation.
Vec2 edgeNormal(const std::vector<Vec2>& pts, std::size_t edge) {
  const Vec2 d = pts[(edge + 1) % pts.size()] - pts[edge];
  const Vec2 right(d.y(), -d.x());  // outward for a counter-clockwise polygon
  const Real sign = signedArea(pts) >= 0.0 ? 1.0 : -1.0;
  const Real len = right.norm();
  return len > 0.0 ? Vec2(sign * right / len) : Vec2(1.0, 0.0);
}

// Distances below this (relative to the shape's size) count as "on the boundary".
Real onBoundaryTolerance(const Shape& s) {
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  s.bounds(lo, hi);
  return 1e-12 * std::max<Real>((hi - lo).maxCoeff(), 1e-300);
}

}  // namespace

bool Shape::contains(const Vec2& p) const {
  return signedDistance(p) <= 0.0;
}

Real Shape::signedDistance(const Vec2& p) const {
  switch (type) {
    case Type::rectangle: {
      const Vec2 c = 0.5 * (min + max);
      const Vec2 half = 0.5 * (max - min);
      const Vec2 q = (p - c).cwiseAbs() - half;
      const Real outside = q.cwiseMax(Vec2::Zero()).norm();
      const Real inside = std::min(q.maxCoeff(), Real(0));
      return outside + inside;
    }
    case Type::circle:
      return (p - center).norm() - radius;
    case Type::polygon: {
      if (points.size() < 3) return std::numeric_limits<Real>::infinity();
      const Real d = nearestOnPolygon(points, p).distance;
      return insidePolygon(points, p) ? -d : d;
    }
  }
  return std::numeric_limits<Real>::infinity();
}

Vec2 Shape::outwardNormal(const Vec2& p) const {
  const Real tol = onBoundaryTolerance(*this);
  switch (type) {
    case Type::rectangle: {
      const Vec2 q = p.cwiseMax(min).cwiseMin(max);
      const Vec2 out = p - q;
      if (out.norm() > tol) return out.normalized();
      // Inside or on the boundary: the normal of the nearest edge (left, right, bottom, top).
      const Real d[4] = {p.x() - min.x(), max.x() - p.x(), p.y() - min.y(), max.y() - p.y()};
      const Vec2 n[4] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
      return n[std::min_element(d, d + 4) - d];
    }
    case Type::circle: {
      const Vec2 r = p - center;
      return r.norm() > tol ? Vec2(r.normalized()) : Vec2(1.0, 0.0);  // centre: any direction
    }
    case Type::polygon: {
      if (points.size() < 3) return Vec2(1.0, 0.0);
      const Nearest near = nearestOnPolygon(points, p);
      if (near.distance <= tol) return edgeNormal(points, near.edge);
      const Vec2 away = (p - near.point) / near.distance;
      return insidePolygon(points, p) ? Vec2(-away) : away;
    }
  }
  return Vec2(1.0, 0.0);
}

void Shape::bounds(Vec2& lo, Vec2& hi) const {
  switch (type) {
    case Type::rectangle:
      lo = min;
      hi = max;
      return;
    case Type::circle:
      lo = center - Vec2::Constant(radius);
      hi = center + Vec2::Constant(radius);
      return;
    case Type::polygon:
      lo = Vec2::Constant(std::numeric_limits<Real>::infinity());
      hi = -lo;
      for (const Vec2& q : points) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      return;
  }
}

}  // namespace mitralsph
