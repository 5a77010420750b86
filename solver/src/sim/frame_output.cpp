#include "mitralsph/sim/frame_output.hpp"

#include "mitralsph/sim/body_metrics.hpp"
#include "mitralsph/sim/probe_sampling.hpp"

namespace mitralsph {

std::map<std::string, int> kindCodes() {
  std::map<std::string, int> k;
  for (int c = 0; c < kKindCount; ++c) k[std::string(kindName(static_cast<Kind>(c)))] = c;
  return k;
}

void writeFrame(ResultWriter& out, const World& w, const std::vector<Vec2>& body_forces) {
  const ParticleSet& ps = w.ps;
  const Index n = ps.n_real;
  std::vector<Real> x(2 * n), v(2 * n);
  std::vector<std::int32_t> kind(n);
  for (Index i = 0; i < n; ++i) {
    x[2 * i] = ps.x[i].x(), x[2 * i + 1] = ps.x[i].y();
    v[2 * i] = ps.v[i].x(), v[2 * i + 1] = ps.v[i].y();
    kind[i] = static_cast<std::int32_t>(ps.kind[i]);
  }
  FrameData f;
  f.time = w.t;
  f.step = w.step;
  f.position = x;
  f.velocity = v;
  f.pressure = std::span<const Real>(ps.p.data(), n);
  f.density = std::span<const Real>(ps.rho.data(), n);
  f.kind = kind;
  f.id = std::span<const std::int64_t>(ps.id.data(), n);
  std::vector<Real> stress;  // N x 4 (Sxx, Sxy, Syy, Szz), zero for particles that are not solid
  if (!w.solid.empty()) {
    stress.assign(4 * static_cast<std::size_t>(n), 0);
    for (Index i = 0; i < n; ++i) {
      const Stress4& S = w.solid.S[i];
      stress[4 * i] = S.xx, stress[4 * i + 1] = S.xy, stress[4 * i + 2] = S.yy;
      stress[4 * i + 3] = S.zz;
    }
    f.stress = stress;
    f.has_leaflet_counts = w.scene.fluid.has_value();
    f.leaflet_crossings = w.leaflet_crossings;
    f.leaflet_put_back = w.leaflet_put_back;
  }
  f.has_exchange_peak = !w.open.empty();
  f.exchange_density_peak = w.exchange_density_peak;
  out.writeFrame(f);
  for (std::size_t b = 0; b < w.scene.bodies.size(); ++b) {
    BodySample sample;
    sample.time = w.t;
    sample.force = b < body_forces.size() ? body_forces[b] : Vec2::Zero();
    const BodyMetrics m = measureBody(w, static_cast<int>(b));
    sample.solid = m.solid;
    sample.tip = m.tip;
    sample.max_von_mises = m.max_von_mises;
    sample.kinetic_energy = m.kinetic;
    sample.elastic_energy = m.elastic;
    out.appendBodySample(w.scene.bodies[b].name, sample);
  }
  const std::vector<ProbeSample> probes = sampleProbes(w);
  for (std::size_t k = 0; k < probes.size(); ++k)
    out.appendProbeSample(w.scene.probes[k].name, probes[k]);
}

}  // namespace mitralsph
