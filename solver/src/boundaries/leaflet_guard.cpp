#include "mitralsph/boundaries/leaflet_guard.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mitralsph {

namespace {

Real cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

std::vector<MidSurface> buildMidSurfaces(const ParticleSet& ps, const SolidState& solid) {
  std::vector<MidSurface> out;
  if (solid.empty()) return out;
  // body -> column -> (sum of positions, count)
  std::map<int, std::map<int, std::pair<Vec2, int>>> acc;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::elastic || solid.column[i] < 0) continue;
    auto& c = acc[ps.body[i]][solid.column[i]];
    if (c.second == 0) c.first = Vec2::Zero();
    c.first += ps.x[i];
    ++c.second;
  }
  for (const auto& [body, columns] : acc) {
    if (columns.size() < 2) continue;
    MidSurface s;
    s.body = body;
    for (const auto& [col, c] : columns) s.points.push_back(c.first / c.second);
    s.lo = s.hi = s.points.front();
    for (const Vec2& p : s.points) s.lo = s.lo.cwiseMin(p), s.hi = s.hi.cwiseMax(p);
    out.push_back(std::move(s));
  }
  return out;
}

void sideOfSurfaces(const ParticleSet& ps, const std::vector<MidSurface>& surfaces, Real reach,
                    std::vector<signed char>& side) {
  side.assign(ps.n_real, 0);
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid) continue;
    const Vec2 x = ps.x[i];
    Real best = reach;
    for (const MidSurface& s : surfaces) {
      if (x.x() < s.lo.x() - reach || x.x() > s.hi.x() + reach || x.y() < s.lo.y() - reach ||
          x.y() > s.hi.y() + reach)
        continue;
      const std::size_t m = s.points.size() - 1;
      for (std::size_t k = 0; k < m; ++k) {
        const Vec2 a = s.points[k], d = s.points[k + 1] - a;
        const Real t = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        const Real dist = (x - a - t * d).norm();
        if (dist >= best) continue;
        best = dist;
        // Beyond the root or the tip the side is not defined: the fluid flows around the tip.
        const bool end = (k == 0 && t <= 0) || (k + 1 == m && t >= 1);
        side[i] = end ? 0 : (cross(d, x - a) > 0 ? 1 : -1);
      }
    }
  }
}

long countCrossings(const std::vector<signed char>& before, const std::vector<signed char>& after) {
  long n = 0;
  const std::size_t m = std::min(before.size(), after.size());
  for (std::size_t i = 0; i < m; ++i)
    if (before[i] != 0 && after[i] != 0 && before[i] != after[i]) ++n;
  return n;
}

}  // namespace mitralsph
