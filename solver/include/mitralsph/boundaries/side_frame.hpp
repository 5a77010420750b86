#pragma once
// The local frame of one side of the channel [0, L] x [0, H]: its line, the inward unit
// normal n, the tangent t, and the tangential extent. xi = (x - origin) . n is the distance
// into the domain; eta = (x - origin) . t runs along the side from 0 to length.
#include <array>

#include "mitralsph/core/types.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

enum class SideId { left = 0, right = 1, bottom = 2, top = 3 };
inline constexpr std::array<SideId, 4> kAllSides = {SideId::left, SideId::right, SideId::bottom,
                                                    SideId::top};

struct SideFrame {
  SideId id;
  Vec2 origin, n, t;
  Real length;
  Real xi(const Vec2& x) const { return (x - origin).dot(n); }
  Real eta(const Vec2& x) const { return (x - origin).dot(t); }
  Vec2 point(Real xi_, Real eta_) const { return origin + xi_ * n + eta_ * t; }
  // Reflection of a point / vector across the side's line.
  Vec2 mirrorPoint(const Vec2& x) const { return x - 2 * xi(x) * n; }
  Vec2 mirrorVector(const Vec2& v) const { return v - 2 * v.dot(n) * n; }
};

inline SideFrame sideFrame(const Domain& d, SideId s) {
  switch (s) {
    case SideId::left:
      return {s, Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), d.height};
    case SideId::right:
      return {s, Vec2(d.length, 0), Vec2(-1, 0), Vec2(0, 1), d.height};
    case SideId::bottom:
      return {s, Vec2(0, 0), Vec2(0, 1), Vec2(1, 0), d.length};
    case SideId::top:
      return {s, Vec2(0, d.height), Vec2(0, -1), Vec2(1, 0), d.length};
  }
  return {s, Vec2::Zero(), Vec2(1, 0), Vec2(0, 1), 0};
}

inline const Side& sideOf(const Domain& d, SideId s) {
  switch (s) {
    case SideId::left:
      return d.left;
    case SideId::right:
      return d.right;
    case SideId::bottom:
      return d.bottom;
    case SideId::top:
      return d.top;
  }
  return d.left;
}

// The two sides at the ends of side s's tangent range: (at eta = 0, at eta = length).
inline std::array<SideId, 2> endSides(SideId s) {
  if (s == SideId::left || s == SideId::right) return {SideId::bottom, SideId::top};
  return {SideId::left, SideId::right};
}

// The wall's tangential velocity as a vector: +x for bottom/top, +y for left/right.
inline Vec2 wallVelocityVector(const Domain& d, SideId s) {
  return sideOf(d, s).wall_velocity * sideFrame(d, s).t;
}

}  // namespace mitralsph
