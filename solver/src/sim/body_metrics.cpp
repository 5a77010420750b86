#include "mitralsph/sim/body_metrics.hpp"

#include <cmath>
#include <limits>

#include "mitralsph/materials/elastic_solid.hpp"

namespace mitralsph {

BodyMetrics measureBody(const World& w, int body) {
  BodyMetrics m;
  const ParticleSet& ps = w.ps;
  const SolidState& sol = w.solid;
  const Body& b = w.scene.bodies[body];
  if (b.kind != Body::Kind::elastic || !b.material || sol.empty()) return m;
  const Index n = std::min<Index>(ps.n_real, static_cast<Index>(sol.S.size()));
  const ElasticModuli e = elasticModuli(*b.material);
  Vec2 centroid = Vec2::Zero();
  Real mass = 0;
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic || ps.body[i] != body) continue;
    centroid += ps.m[i] * sol.x0[i];
    mass += ps.m[i];
  }
  if (mass == 0) return m;
  centroid /= mass;
  m.solid = true;
  Real far = -std::numeric_limits<Real>::infinity();
  ParticleId tip_id = 0;
  for (Index i = 0; i < n; ++i) {
    if (ps.kind[i] != Kind::elastic || ps.body[i] != body) continue;
    const Real d = b.clamp ? b.clamp->signedDistance(sol.x0[i]) : (sol.x0[i] - centroid).norm();
    if (d > far || (d == far && ps.id[i] < tip_id)) far = d, tip_id = ps.id[i], m.tip = ps.x[i];
    const Stress4& S = sol.S[i];
    m.max_von_mises = std::max(m.max_von_mises, std::sqrt(1.5) * S.norm());
    m.kinetic += 0.5 * ps.m[i] * ps.v[i].squaredNorm();
    const Real V = ps.m[i] / ps.rho[i];
    const Real SS = S.norm() * S.norm();
    m.elastic += V * (SS / (4 * e.G) + (std::isfinite(e.K) ? ps.p[i] * ps.p[i] / (2 * e.K) : 0));
  }
  return m;
}

}  // namespace mitralsph
