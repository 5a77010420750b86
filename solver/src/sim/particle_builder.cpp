#include "mitralsph/sim/particle_builder.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "mitralsph/boundaries/side_frame.hpp"

namespace mitralsph {

namespace {

int layersOf(const Side& s) {
  switch (s.type) {
    case Side::Type::wall:
      return kWallLayers;
    case Side::Type::inlet:
    case Side::Type::outlet:
      return kBufferLayers;
    default:
      return 0;
  }
}

// Sum over a full lattice of W(|r|) dx dy: the kernel's discrete normalisation. Scaling the
// mass by it makes the summation density of a lattice exactly rho0, so the pressure equation's
// source vanishes at rest.
Real latticeSum(const AnyKernel& kernel, Real dx, Real dy) {
  return std::visit(
      [&](const auto& k) {
        const int n = static_cast<int>(std::ceil(k.support() / std::min(dx, dy))) + 1;
        Real s = 0;
        for (int i = -n; i <= n; ++i)
          for (int j = -n; j <= n; ++j) s += k.W(std::hypot(i * dx, j * dy));
        return s * dx * dy;
      },
      kernel);
}

// A fluid cell mostly inside an elastic body is left to the body.
constexpr Real kMinCellShare = 0.25;

struct CellShare {
  Real fraction = 1;
  Vec2 centroid;
};

// The share of the fluid cell centred at x (dx by dy) outside every elastic body, and that
// part's centroid, sampled on 8 x 8 points (exact for bodies whose edges sit on eighths of
// the cell, as the paper's leaflet does on a 1 mm or 0.5 mm lattice).
CellShare fluidShareOfCell(const Scene& scene, const Vec2& x, Real dx, Real dy) {
  CellShare out;
  out.centroid = x;
  bool near = false;
  for (const Body& b : scene.bodies) {
    if (b.kind != Body::Kind::elastic) continue;
    Vec2 lo, hi;
    b.shape.bounds(lo, hi);
    near = near || (x.x() + dx / 2 > lo.x() && x.x() - dx / 2 < hi.x() && x.y() + dy / 2 > lo.y() &&
                    x.y() - dy / 2 < hi.y());
  }
  if (!near) return out;
  constexpr int kSamples = 8;
  int free = 0;
  Vec2 sum = Vec2::Zero();
  for (int a = 0; a < kSamples; ++a)
    for (int c = 0; c < kSamples; ++c) {
      const Vec2 q = x + Vec2(((a + 0.5) / kSamples - 0.5) * dx, ((c + 0.5) / kSamples - 0.5) * dy);
      const bool covered = std::any_of(scene.bodies.begin(), scene.bodies.end(), [&](auto& b) {
        return b.kind == Body::Kind::elastic && b.shape.contains(q);
      });
      if (!covered) ++free, sum += q;
    }
  out.fraction = static_cast<Real>(free) / (kSamples * kSamples);
  if (free > 0) out.centroid = sum / free;
  return out;
}

// The shares of the channel's cells that an elastic body cuts, with the small ones merged: a
// cell left with less than half its area outside the body gives its share to the neighbour
// on its free side (the one its free part's centroid points to) when that neighbour keeps
// at least half of its own, which then sits at the two parts' common centroid with their
// mass. A quarter-mass particle pressed against the body (the paper's leaflet on a 0.667 mm
// lattice) was the first place the fluid's density drifted by 10%.
std::map<std::pair<int, int>, CellShare> cutCells(const Scene& scene, int nx, int ny, Real dx,
                                                  Real dy) {
  std::map<std::pair<int, int>, CellShare> cells;
  for (const Body& b : scene.bodies) {
    if (b.kind != Body::Kind::elastic) continue;
    Vec2 lo, hi;
    b.shape.bounds(lo, hi);
    const int i0 = std::max(0, static_cast<int>(std::floor(lo.x() / dx))),
              i1 = std::min(nx - 1, static_cast<int>(std::floor(hi.x() / dx)));
    const int j0 = std::max(0, static_cast<int>(std::floor(lo.y() / dy))),
              j1 = std::min(ny - 1, static_cast<int>(std::floor(hi.y() / dy)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        cells[{i, j}] = fluidShareOfCell(scene, Vec2((i + 0.5) * dx, (j + 0.5) * dy), dx, dy);
  }
  for (auto& [ij, c] : cells) {
    if (c.fraction <= 0 || c.fraction >= 0.5) continue;
    const Vec2 d = c.centroid - Vec2((ij.first + 0.5) * dx, (ij.second + 0.5) * dy);
    const std::pair<int, int> to = std::abs(d.x()) >= std::abs(d.y())
                                       ? std::pair{ij.first + (d.x() > 0 ? 1 : -1), ij.second}
                                       : std::pair{ij.first, ij.second + (d.y() > 0 ? 1 : -1)};
    if (to.first < 0 || to.first >= nx || to.second < 0 || to.second >= ny) continue;
    const Vec2 x_to((to.first + 0.5) * dx, (to.second + 0.5) * dy);
    const bool in_wall = std::any_of(scene.bodies.begin(), scene.bodies.end(), [&](auto& b) {
      return b.kind == Body::Kind::wall && b.shape.contains(x_to);
    });
    if (in_wall) continue;
    auto it = cells.find(to);
    if (it == cells.end()) it = cells.emplace(to, CellShare{1, x_to}).first;
    CellShare& n = it->second;
    if (n.fraction < 0.5 || n.fraction > 1) continue;  // small itself, or already merged
    n.centroid = (n.fraction * n.centroid + c.fraction * c.centroid) / (n.fraction + c.fraction);
    n.fraction += c.fraction;
    c.fraction = 0;
  }
  return cells;
}

}  // namespace

Discretisation discretise(const Scene& scene) {
  Discretisation d;
  const Real dx = scene.resolution.dx;
  d.dx = scene.domain.length / std::max(1L, std::lround(scene.domain.length / dx));
  d.dy = scene.domain.height / std::max(1L, std::lround(scene.domain.height / dx));
  d.h = kHOverDx * std::max(d.dx, d.dy);
  d.rho0 = scene.fluid ? scene.fluid->density : 1000.0;
  d.lattice_sum = latticeSum(makeKernel(scene.method.kernel, d.h), d.dx, d.dy);
  d.mass = d.rho0 * d.dx * d.dy / d.lattice_sum;
  return d;
}

BuiltScene buildParticles(const Scene& scene) {
  BuiltScene out;
  out.disc = discretise(scene);
  const Discretisation& D = out.disc;
  const Domain& dom = scene.domain;
  const int nx = static_cast<int>(std::lround(dom.length / D.dx));
  const int ny = static_cast<int>(std::lround(dom.height / D.dy));
  const int el = layersOf(dom.left), er = layersOf(dom.right);
  const int eb = layersOf(dom.bottom), et = layersOf(dom.top);
  ParticleSet& ps = out.particles;
  ps.reserve(static_cast<std::size_t>(nx + el + er) * (ny + eb + et));
  const auto cut = cutCells(scene, nx, ny, D.dx, D.dy);

  auto wallParticle = [&](const Vec2& x, const Vec2& normal, Real depth, const Vec2& uw, int body) {
    const Index i = ps.add(Kind::wall, x, Vec2::Zero(), D.mass, D.rho0, out.next_id++);
    ps.wall_normal[i] = normal;
    ps.wall_depth[i] = depth;
    ps.wall_velocity[i] = uw;
    ps.body[i] = static_cast<std::int16_t>(body);
  };

  for (int j = -eb; j < ny + et; ++j) {
    for (int i = -el; i < nx + er; ++i) {
      const Vec2 x((i + 0.5) * D.dx, (j + 0.5) * D.dy);
      const bool outX = i < 0 || i >= nx, outY = j < 0 || j >= ny;
      const SideId sx = i < 0 ? SideId::left : SideId::right;
      const SideId sy = j < 0 ? SideId::bottom : SideId::top;
      if (outX && outY) {
        // Corner: wall when either adjacent side is a wall (e.g. the bottom wall runs under
        // an inlet's buffer). With two walls the normal points to the corner.
        const bool wx = sideOf(dom, sx).type == Side::Type::wall;
        const bool wy = sideOf(dom, sy).type == Side::Type::wall;
        if (!wx && !wy) continue;
        const SideFrame fx = sideFrame(dom, sx), fy = sideFrame(dom, sy);
        if (wx && wy) {
          const Vec2 corner(sx == SideId::left ? 0 : dom.length,
                            sy == SideId::bottom ? 0 : dom.height);
          const Vec2 d = corner - x;
          wallParticle(x, d.normalized(), d.norm(), Vec2::Zero(), -1);
        } else if (wy) {
          wallParticle(x, fy.n, -fy.xi(x), wallVelocityVector(dom, sy), -1);
        } else {
          wallParticle(x, fx.n, -fx.xi(x), wallVelocityVector(dom, sx), -1);
        }
        continue;
      }
      if (outX || outY) {
        const SideId s = outX ? sx : sy;
        if (sideOf(dom, s).type == Side::Type::wall) {
          const SideFrame f = sideFrame(dom, s);
          wallParticle(x, f.n, -f.xi(x), wallVelocityVector(dom, s), -1);
        }
        continue;  // buffers are seeded by their open boundary
      }
      // Inside the channel: a wall body's particle (its outer layers only) or fluid.
      int in_body = -1;
      for (std::size_t b = 0; b < scene.bodies.size(); ++b)
        if (scene.bodies[b].kind == Body::Kind::wall && scene.bodies[b].shape.contains(x))
          in_body = static_cast<int>(b);
      if (in_body >= 0) {
        const Shape& s = scene.bodies[in_body].shape;
        const Real depth = -s.signedDistance(x);
        if (depth < kWallLayers * std::max(D.dx, D.dy))
          wallParticle(x, s.outwardNormal(x), depth, Vec2::Zero(), in_body);
        continue;
      }
      if (!scene.fluid) continue;
      // Fluid: the part of the particle's cell outside every elastic body (whose own lattice
      // fills it), at that part's centroid with that share of the mass, so that a leaflet
      // thinner than the fluid spacing leaves neither a void nor an overlap (small shares
      // merged into a neighbour: cutCells).
      const auto c = cut.find({i, j});
      const CellShare share = c != cut.end() ? c->second : CellShare{1, x};
      if (share.fraction >= kMinCellShare)
        ps.add(Kind::fluid, share.centroid, Vec2::Zero(), share.fraction * D.mass, D.rho0,
               out.next_id++);
    }
  }

  // Elastic bodies: their own lattice of spacing dx (the body's, default the fluid's), aligned
  // with the body's bounding box, mass rho_s dx^2 (the density comes from continuity, so no
  // kernel normalisation is needed).
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Body& body = scene.bodies[b];
    if (body.kind != Body::Kind::elastic || !body.material) continue;
    const Real dxb = bodySpacing(scene, body);
    const Real rho_s = body.material->density;
    Vec2 lo, hi;
    body.shape.bounds(lo, hi);
    const int mx = std::max(1, static_cast<int>(std::lround((hi.x() - lo.x()) / dxb)));
    const int my = std::max(1, static_cast<int>(std::lround((hi.y() - lo.y()) / dxb)));
    for (int j = 0; j < my; ++j)
      for (int i = 0; i < mx; ++i) {
        const Vec2 x = lo + Vec2((i + 0.5) * dxb, (j + 0.5) * dxb);
        if (!body.shape.contains(x)) continue;
        const Index k =
            ps.add(Kind::elastic, x, Vec2::Zero(), rho_s * dxb * dxb, rho_s, out.next_id++);
        ps.body[k] = static_cast<std::int16_t>(b);
      }
  }

  if (scene.fluid) {
    for (SideId s : kAllSides) {
      const Side::Type t = sideOf(dom, s).type;
      if (t != Side::Type::inlet && t != Side::Type::outlet) continue;
      const bool vertical = s == SideId::left || s == SideId::right;
      OpenBoundary::Lattice lat{vertical ? D.dx : D.dy, vertical ? D.dy : D.dx, kBufferLayers,
                                D.mass, D.rho0};
      out.open.emplace_back(dom, s, lat);
      out.open.back().seed(ps, out.next_id);
    }
  }
  return out;
}

}  // namespace mitralsph
