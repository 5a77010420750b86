#include "mitralsph/boundaries/leaflet_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace mitralsph {

namespace {

Real cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

std::vector<MidSurface> buildMidSurfaces(const ParticleSet& ps, const SolidState& solid,
                                         const std::vector<Real>& body_spacing) {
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
    for (const auto& [col, c] : columns) {
      s.points.push_back(c.first / c.second);
      s.columns.push_back(col);
      if (!body_spacing.empty()) s.half_thickness.push_back(0.5 * c.second * body_spacing[body]);
    }
    s.lo = s.hi = s.points.front();
    for (const Vec2& p : s.points) s.lo = s.lo.cwiseMin(p), s.hi = s.hi.cwiseMax(p);
    out.push_back(std::move(s));
  }
  return out;
}

namespace {

// A point of a mid-surface: its segment k, the position t along it (0..1; below 0 beyond the
// root when the surface goes on through it), the signed offset of x from the segment's line
// (positive on the +1 side) and whether it lies beyond the root or the tip, where the side
// is not defined (the fluid flows around the tip).
struct SurfacePoint {
  int segment = -1;
  Real at = 0, offset = 0;
  bool end = false;
};

// The point of s nearest x if it is closer than `best` (then lowered to its distance).
bool nearer(const MidSurface& s, const Vec2& x, bool through_root, Real& best, SurfacePoint& p) {
  bool found = false;
  const std::size_t m = s.points.size() - 1;
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2 a = s.points[k], d = s.points[k + 1] - a;
    const Real lo = through_root && k == 0 ? -std::numeric_limits<Real>::infinity() : 0.0;
    const Real t = std::clamp((x - a).dot(d) / d.squaredNorm(), lo, 1.0);
    const Real dist = (x - a - t * d).norm();
    if (dist >= best) continue;
    best = dist, found = true;
    p.segment = static_cast<int>(k), p.at = t, p.offset = cross(d, x - a) / d.norm();
    p.end = (k == 0 && t <= 0 && !through_root) || (k + 1 == m && t >= 1);
  }
  return found;
}

// Side of each real fluid particle (every real particle with `with_root`, the surface then
// going on beyond its root), and where its nearest surface point is.
void locate(const ParticleSet& ps, const std::vector<MidSurface>& surfaces, Real reach,
            std::vector<signed char>& side, std::vector<int>* surf, std::vector<int>* seg,
            std::vector<Real>* at, bool with_root = false) {
  side.assign(ps.n_real, 0);
  if (surf) surf->assign(ps.n_real, -1), seg->assign(ps.n_real, -1), at->assign(ps.n_real, 0);
  for (Index i = 0; i < ps.n_real; ++i) {
    if (!with_root && ps.kind[i] != Kind::fluid) continue;
    const Vec2 x = ps.x[i];
    Real best = reach;
    for (std::size_t si = 0; si < surfaces.size(); ++si) {
      const MidSurface& s = surfaces[si];
      if (x.x() < s.lo.x() - reach || x.x() > s.hi.x() + reach || x.y() < s.lo.y() - reach ||
          x.y() > s.hi.y() + reach)
        continue;
      SurfacePoint p;
      if (!nearer(s, x, with_root, best, p)) continue;
      const Real c = p.offset;
      side[i] = p.end || (with_root && std::abs(c) < 1e-3 * reach) ? 0 : (c > 0 ? 1 : -1);
      if (surf) (*surf)[i] = static_cast<int>(si), (*seg)[i] = p.segment, (*at)[i] = p.at;
    }
  }
}

}  // namespace

void sideOfSurfaces(const ParticleSet& ps, const std::vector<MidSurface>& surfaces, Real reach,
                    std::vector<signed char>& side) {
  locate(ps, surfaces, reach, side, nullptr, nullptr, nullptr);
}

void sideOfSurfacesWithRoot(const ParticleSet& ps, const std::vector<MidSurface>& surfaces,
                            Real reach, std::vector<signed char>& side) {
  locate(ps, surfaces, reach, side, nullptr, nullptr, nullptr, true);
}

void shieldAcrossSurfaces(const ParticleSet& ps, const NeighborList& nl,
                          const std::vector<MidSurface>& surfaces, Real reach,
                          FluidShield& shield) {
  std::vector<signed char>& side = shield.fluid_side;
  std::vector<signed char>& other = shield.side;
  locate(ps, surfaces, reach, side, &shield.surface, &shield.segment, &shield.at);
  locate(ps, surfaces, reach, other, nullptr, nullptr, nullptr, true);
  shield.across.assign(nl.pairs(), 0);
  const Index n = ps.n_real;
  for (Index i = 0; i < n; ++i) {
    const bool fluid = ps.kind[i] == Kind::fluid;
    if (fluid ? side[i] == 0 : (ps.kind[i] != Kind::elastic || other[i] == 0)) continue;
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.j[k];  // images (j >= n_real) lie beyond a domain side, not a body
      if (j >= n) continue;
      if (fluid && ps.kind[j] == Kind::fluid) {
        shield.across[k] = side[j] == -side[i] && shield.surface[j] == shield.surface[i];
      } else if (fluid && (ps.kind[j] == Kind::elastic || ps.kind[j] == Kind::wall)) {
        // The body's far half and the wall under its root's far side: their pressure is the
        // far side's.
        shield.across[k] = other[j] == -side[i];
      } else if (!fluid && ps.kind[j] == Kind::fluid) {
        shield.across[k] = side[j] == -other[i];  // an elastic particle and far-side fluid
      }
    }
  }
}

namespace {

// Column means of a per-particle velocity u, per surface point.
std::vector<std::vector<Vec2>> columnVelocities(const ParticleSet& ps, const SolidState& solid,
                                                const std::vector<MidSurface>& surfaces,
                                                const std::vector<Vec2>& u) {
  std::map<std::pair<int, int>, std::pair<Vec2, int>> acc;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::elastic || solid.column[i] < 0) continue;
    auto& c = acc[{ps.body[i], solid.column[i]}];
    if (c.second == 0) c.first = Vec2::Zero();
    c.first += u[i];
    ++c.second;
  }
  std::vector<std::vector<Vec2>> pv(surfaces.size());
  for (std::size_t si = 0; si < surfaces.size(); ++si)
    for (int col : surfaces[si].columns) {
      const auto& c = acc[{surfaces[si].body, col}];
      pv[si].push_back(c.second > 0 ? Vec2(c.first / c.second) : Vec2(Vec2::Zero()));
    }
  return pv;
}

}  // namespace

void setShieldVelocity(const ParticleSet& ps, const SolidState& solid,
                       const std::vector<MidSurface>& surfaces, const std::vector<Vec2>& u,
                       FluidShield& shield) {
  const std::vector<std::vector<Vec2>> pv = columnVelocities(ps, solid, surfaces, u);
  shield.v.assign(ps.n_real, Vec2::Zero());
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] == Kind::elastic) {
      shield.v[i] = u[i];  // an elastic particle is the body: the far fluid sees it move
      continue;
    }
    const int si = shield.surface[i], k = shield.segment[i];
    if (si < 0) continue;
    const Real t = shield.at[i];
    shield.v[i] = (1 - t) * pv[si][k] + t * pv[si][k + 1];
  }
}

long keepFluidOutOfBodies(ParticleSet& ps, const SolidState& solid,
                          const std::vector<MidSurface>& surfaces,
                          const std::vector<signed char>& side_before,
                          const std::vector<Vec2>& u_body) {
  const std::vector<std::vector<Vec2>> pv = columnVelocities(ps, solid, surfaces, u_body);
  long put_back = 0;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid || side_before[i] == 0) continue;
    // The nearest point of any surface, if it lies in a surface's interior.
    Real best = std::numeric_limits<Real>::infinity();
    int best_s = -1;
    SurfacePoint p;
    for (std::size_t si = 0; si < surfaces.size(); ++si)
      if (nearer(surfaces[si], ps.x[i], false, best, p)) best_s = static_cast<int>(si);
    if (best_s < 0 || p.end) continue;
    const MidSurface& s = surfaces[best_s];
    const int best_k = p.segment;
    const Real at = p.at, offset = p.offset;
    const Real half = (1 - at) * s.half_thickness[best_k] + at * s.half_thickness[best_k + 1];
    const Real side = side_before[i];
    if (side * offset >= half) continue;  // outside the body on its own side
    const Vec2 a = s.points[best_k], d = s.points[best_k + 1] - a;
    const Vec2 n = side * Vec2(-d.y(), d.x()) / d.norm();  // the face's outward normal
    ps.x[i] = a + at * d + half * n;
    const Vec2 vb = (1 - at) * pv[best_s][best_k] + at * pv[best_s][best_k + 1];
    const Real into = (ps.v[i] - vb).dot(n);
    if (into < 0) ps.v[i] -= into * n;
    ++put_back;
  }
  return put_back;
}

long countCrossings(const std::vector<signed char>& before, const std::vector<signed char>& after) {
  long n = 0;
  const std::size_t m = std::min(before.size(), after.size());
  for (std::size_t i = 0; i < m; ++i)
    if (before[i] != 0 && after[i] != 0 && before[i] != after[i]) ++n;
  return n;
}

ThinBodyGuard guardThinBodies(ParticleSet& ps, const SolidState& solid,
                              const std::vector<Real>& body_spacing,
                              const std::vector<signed char>& side_before, Real reach,
                              bool no_penetration, std::vector<signed char>& side_after) {
  ThinBodyGuard g;
  const std::vector<MidSurface> after = buildMidSurfaces(ps, solid, body_spacing);
  if (no_penetration) g.put_back = keepFluidOutOfBodies(ps, solid, after, side_before, ps.v);
  sideOfSurfaces(ps, after, reach, side_after);
  g.crossings = countCrossings(side_before, side_after);
  return g;
}

}  // namespace mitralsph
