#include "mitralsph/boundaries/open_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace mitralsph {

OpenBoundary::OpenBoundary(const Domain& domain, SideId side, const Lattice& lattice)
    : side_(sideOf(domain, side)), frame_(sideFrame(domain, side)), lattice_(lattice) {
  kind_ = side_.type == Side::Type::inlet ? Kind::inlet_buffer : Kind::outlet_buffer;
  const auto ends = endSides(side);
  wall_at_start_ = sideOf(domain, ends[0]).type == Side::Type::wall;
  wall_at_end_ = sideOf(domain, ends[1]).type == Side::Type::wall;
  rows_ = std::max(1, static_cast<int>(std::lround(frame_.length / lattice_.dt)));
  row_speed_.assign(rows_, 0);
  prev_speed_.assign(rows_, 0);
}

std::vector<Real> OpenBoundary::state() const {
  std::vector<Real> s(row_speed_);
  s.insert(s.end(), prev_speed_.begin(), prev_speed_.end());
  return s;
}

void OpenBoundary::setState(const std::vector<Real>& s) {
  if (s.size() != 2 * static_cast<std::size_t>(rows_))
    throw std::runtime_error("checkpoint: open boundary state has the wrong size");
  const auto r = static_cast<std::ptrdiff_t>(rows_);
  row_speed_.assign(s.begin(), s.begin() + r);
  prev_speed_.assign(s.begin() + r, s.end());
}

int OpenBoundary::rowOf(Real eta) const {
  return std::clamp(static_cast<int>(std::floor(eta / lattice_.dt)), 0, rows_ - 1);
}

// Parabolic inlet: zero on a wall end, maximum on the centre line; a symmetry end is the
// centre line of the full channel.
Real OpenBoundary::profile(Real eta) const {
  if (side_.profile == Side::Profile::uniform) return 1;
  const Real s = std::clamp(eta / frame_.length, 0.0, 1.0);
  if (wall_at_start_ && wall_at_end_) return 4 * s * (1 - s);
  if (wall_at_start_) return s * (2 - s);
  if (wall_at_end_) return 1 - s * s;
  return 1;
}

Real OpenBoundary::inletSpeed(Real eta, Real t) const {
  return side_.velocity.scalarAt(t) * profile(eta);
}

Vec2 OpenBoundary::acceleration(const Vec2& x, Real t) const {
  if (!isInlet()) return Vec2::Zero();
  const Real eps = 1e-6 * side_.velocity.period;
  const Real dudt = (side_.velocity.scalarAt(t + eps) - side_.velocity.scalarAt(t - eps)) /
                    (2 * eps) * profile(frame_.eta(x));
  return dudt * frame_.n;
}

void OpenBoundary::seed(ParticleSet& ps, ParticleId& next_id) const {
  for (int r = 0; r < rows_; ++r) {
    const Real eta = (r + 0.5) * lattice_.dt;
    for (int k = 0; k < lattice_.layers; ++k) {
      const Real xi = -(k + 0.5) * lattice_.dn;
      ps.add(kind_, frame_.point(xi, eta), Vec2::Zero(), lattice_.mass, lattice_.density,
             next_id++);
    }
  }
}

void OpenBoundary::prepare(ParticleSet& ps, Real t) {
  prev_speed_ = row_speed_;
  if (isInlet()) {
    for (int r = 0; r < rows_; ++r) row_speed_[r] = inletSpeed((r + 0.5) * lattice_.dt, t);
  } else {
    // Zero-gradient outlet: each row moves with the mean normal velocity of the fluid in a
    // band of the buffer's depth inside the domain next to it. (One speed for all rows, the
    // band's mean, was tried on 2026-12-24: the leaflet's scene then ran three periods at the
    // test resolution, but the channel without the leaflet stopped at its reversal, t =
    // 0.525 s: the fluid by the wall reverses first, pulled away from a strip that moved with
    // the mean, and the strip's first particle entered a hole, -13% density.)
    sum_.assign(rows_, 0);
    cnt_.assign(rows_, 0);
    Real all = 0, n_all = 0;
    for (Index i = 0; i < ps.n_real; ++i) {
      if (ps.kind[i] != Kind::fluid) continue;
      const Real xi = frame_.xi(ps.x[i]);
      if (xi < 0 || xi >= depth()) continue;
      const Real eta = frame_.eta(ps.x[i]);
      if (eta < 0 || eta > frame_.length) continue;
      const Real un = ps.v[i].dot(frame_.n);
      const int r = rowOf(eta);
      sum_[r] += un, cnt_[r] += 1, all += un, n_all += 1;
    }
    const Real mean = n_all > 0 ? all / n_all : 0;
    for (int r = 0; r < rows_; ++r) row_speed_[r] = cnt_[r] > 0 ? sum_[r] / cnt_[r] : mean;
  }
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == kind_) ps.v[i] = row_speed_[rowOf(frame_.eta(ps.x[i]))] * frame_.n;
}

void OpenBoundary::sponge(const ParticleSet& ps, Real t, Real dt, std::vector<Vec2>& u) const {
  const Real width = side_.sponge_width;
  if (!isInlet() || width <= 0) return;
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != Kind::fluid) continue;
    const Real xi = frame_.xi(ps.x[i]);
    if (xi < 0 || xi >= width) continue;
    const Real s = 1 - xi / width, sigma = side_.sponge_rate * s * s;
    const Vec2 target = inletSpeed(frame_.eta(ps.x[i]), t) * frame_.n;
    u[i] = (u[i] + dt * sigma * target) / (1 + dt * sigma);
  }
}

void OpenBoundary::alongSide(const ParticleSet& ps, std::vector<Vec2>& d) const {
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == kind_ && frame_.xi(ps.x[i]) < 0) d[i] -= d[i].dot(frame_.n) * frame_.n;
}

void alongOpenSides(const std::vector<OpenBoundary>& open, const ParticleSet& ps,
                    std::vector<Vec2>& d) {
  for (const OpenBoundary& ob : open) ob.alongSide(ps, d);
}

Real OpenBoundary::inflow() const {
  Real q = 0;
  for (Real u : row_speed_) q += u * lattice_.dt;
  return q;
}

void OpenBoundary::shiftOutletSpeed(ParticleSet& ps, Real c) {
  if (isInlet()) return;
  for (Real& u : row_speed_) u += c;
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == kind_) ps.v[i] += c * frame_.n;
}

void prepareOpenBoundaries(std::vector<OpenBoundary>& open, ParticleSet& ps, Real t, bool balance) {
  Real net = 0, outlet_length = 0;
  for (OpenBoundary& ob : open) {
    ob.prepare(ps, t);
    net += ob.inflow();
    if (!ob.isInlet()) outlet_length += ob.length();
  }
  if (!balance || outlet_length <= 0) return;
  const Real c = -net / outlet_length;
  for (OpenBoundary& ob : open) ob.shiftOutletSpeed(ps, c);
}

void OpenBoundary::exchange(ParticleSet& ps, Real dt, std::vector<char>& remove,
                            std::vector<Spawn>& spawned) {
  const Real d = depth();
  for (Index i = 0; i < ps.n_real; ++i) {
    const Real xi = frame_.xi(ps.x[i]);
    const Real eta = frame_.eta(ps.x[i]);
    const bool along = eta >= 0 && eta <= frame_.length;
    if (ps.kind[i] == Kind::fluid && along && xi < 0) {
      ps.kind[i] = kind_;  // fluid leaving the domain through this side
      ps.rho[i] = lattice_.density;
    } else if (ps.kind[i] == kind_) {
      if (xi >= 0) {
        ps.kind[i] = Kind::fluid;  // buffer entering the domain
      } else if (xi < -d) {
        remove[i] = 1;  // left the strip's far edge
      }
    }
  }
  // Refill each row from the back: while the deepest buffer particle of a row (converted
  // fluid included, wherever it sits) is a spacing or more inside the far edge, a new one goes
  // one spacing behind it. Rows flowing out only drain: their particles leave through the far
  // edge, and refilling a row that drained empty would drop particles onto the converted
  // fluid that sits between rows.
  // Converted fluid sits anywhere across its row, so a new particle on the row's centre line
  // could begin beside one near the edge of the next row, 0.6 spacings from it: the default
  // scene stopped at t = 1.07 s as such a pair entered through the inlet (+10% density) when
  // its inflow resumed (2026-12-21). A new particle takes the first place, from one spacing
  // behind the deepest on the centre line outwards, that keeps kGap spacings from the strip's
  // other particles (the best of them if none does): the rows move together, so a place that
  // is blocked now stays blocked.
  constexpr Real kGap = 0.8;
  deepest_.assign(rows_, 0.5 * lattice_.dn);  // an empty row fills from the side's line
  near_.clear();
  for (Index i = 0; i < ps.n_real; ++i) {
    if (ps.kind[i] != kind_ || remove[i]) continue;
    const Real xi = frame_.xi(ps.x[i]), eta = frame_.eta(ps.x[i]);
    const int r = rowOf(eta);
    deepest_[r] = std::min(deepest_[r], xi);
    near_.push_back({xi, eta});
  }
  // The nearest other particle's distance from (xi, eta), in spacings (a square lattice).
  const auto clearance = [&](Real xi, Real eta) {
    Real d2 = std::numeric_limits<Real>::infinity();
    for (const auto& q : near_)
      d2 = std::min(d2, ((q[0] - xi) * (q[0] - xi) + (q[1] - eta) * (q[1] - eta)) /
                            (lattice_.dn * lattice_.dt));
    return std::sqrt(d2);
  };
  constexpr Real kBack[] = {1.0, 1.15, 1.3}, kAcross[] = {0, 0.2, -0.2, 0.35, -0.35};
  for (int r = 0; r < rows_; ++r) {
    if (row_speed_[r] <= 0) continue;  // outflow through this side: the strip only drains
    const Real centre = (r + 0.5) * lattice_.dt;
    for (Real front = deepest_[r]; front - lattice_.dn >= -d;) {
      Real best_xi = front - lattice_.dn, best_eta = centre, best = -1;
      for (Real back : kBack) {
        for (Real across : kAcross) {
          const Real xi = front - back * lattice_.dn, eta = centre + across * lattice_.dt;
          if (xi < -d) continue;
          if (const Real c = clearance(xi, eta); c > best) best = c, best_xi = xi, best_eta = eta;
          if (best >= kGap) break;
        }
        if (best >= kGap) break;
      }
      near_.push_back({best_xi, best_eta});
      spawned.push_back({frame_.point(best_xi, best_eta), row_speed_[r] * frame_.n});
      front = best_xi;
    }
  }
  (void)dt;
}

}  // namespace mitralsph
