#include "mitralsph/sim/probe_sampling.hpp"

#include <cmath>
#include <limits>

namespace mitralsph {

ProbeSampler::ProbeSampler(const World& w) : w_(w) {
  cells_.build(w.ps.x, w.ps.n_real, 2 * w.disc.h);
}

FluidSample ProbeSampler::at(const Vec2& x) const {
  const ParticleSet& ps = w_.ps;
  const Real s2 = 4 * w_.disc.h * w_.disc.h;
  Real sw = 0, sp = 0;
  Vec2 su = Vec2::Zero();
  std::visit(
      [&](const auto& k) {
        cells_.forEachNear(x, [&](Index j) {
          if (ps.kind[j] != Kind::fluid) return;
          const Real r2 = (x - ps.x[j]).squaredNorm();
          if (r2 >= s2) return;
          const Real wj = ps.m[j] / ps.rho[j] * k.W(std::sqrt(r2));
          sw += wj, sp += wj * ps.p[j], su += wj * ps.v[j];
        });
      },
      w_.kernel);
  FluidSample f;
  if (sw <= 0) return f;
  f.found = true;
  f.pressure = sp / sw;
  f.velocity = su / sw;
  return f;
}

Real ProbeSampler::flowRate(const Vec2& from, const Vec2& to) const {
  const Vec2 d = to - from;
  const Real len = d.norm();
  const Vec2 n(d.y() / len, -d.x() / len);
  const Real spacing = 0.5 * std::min(w_.disc.dx, w_.disc.dy);
  const int m = std::max(1, static_cast<int>(std::ceil(len / spacing)));
  Real q = 0;
  for (int k = 0; k < m; ++k) {
    const FluidSample f = at(from + (k + 0.5) / m * d);
    if (f.found) q += f.velocity.dot(n);
  }
  return q * len / m;
}

std::vector<ProbeSample> sampleProbes(const World& w) {
  std::vector<ProbeSample> out;
  if (w.scene.probes.empty()) return out;
  const ProbeSampler sampler(w);
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  for (const Probe& p : w.scene.probes) {
    ProbeSample s;
    s.time = w.t;
    if (p.type == Probe::Type::section) {
      s.type = ProbeSample::Type::section;
      s.flow_rate = sampler.flowRate(p.from, p.to);
    } else {
      const FluidSample f = sampler.at(p.at);
      s.pressure = f.found ? f.pressure : nan;
      s.velocity = f.found ? f.velocity : Vec2(nan, nan);
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace mitralsph
