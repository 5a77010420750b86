#include "mitralsph/sim/stability_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mitralsph/sim/time_step.hpp"

namespace mitralsph {

namespace {

constexpr std::size_t kReported = 10;

// Keeps the worst few offenders of one check.
struct Offenders {
  std::vector<std::pair<Real, Index>> list;
  void add(Real badness, Index i) { list.emplace_back(badness, i); }
  bool empty() const { return list.empty(); }
  Diagnosis make(const World& w, std::string reason, std::string limit, std::string message,
                 const std::vector<Real>& values) {
    std::sort(list.begin(), list.end(), [](auto& a, auto& b) { return a.first > b.first; });
    Diagnosis d;
    d.reason = std::move(reason);
    d.limit = std::move(limit);
    std::ostringstream m;
    m << message << " (" << list.size() << " particles) at step " << w.step << ", t = " << w.t
      << " s";
    d.message = m.str();
    d.step = w.step;
    d.time = w.t;
    for (std::size_t k = 0; k < std::min(kReported, list.size()); ++k)
      d.particles.push_back(describeParticle(w.ps, list[k].second, values[list[k].second]));
    return d;
  }
};

}  // namespace

OffendingParticle describeParticle(const ParticleSet& ps, Index i, Real value) {
  OffendingParticle o;
  o.id = ps.id[i];
  o.kind = static_cast<int>(ps.kind[i]);
  o.position = ps.x[i];
  o.velocity = ps.v[i];
  o.pressure = ps.p[i];
  o.density = ps.rho[i];
  o.value = value;
  return o;
}

StabilityLimits stabilityLimits(const World& w, Real dt0) {
  StabilityLimits lim;
  // A speed far above anything the scene drives: inlets and walls, and the scale of a
  // body-force-driven flow (|a| H^2 / nu for viscous, sqrt(|a| H) for inertial).
  Real u = speedBound(w);
  const Real a = w.scene.body_force.maxMagnitude();
  const Real H = std::min(w.scene.domain.height, w.scene.domain.length);
  if (a > 0) {
    const Real nu = w.scene.fluid ? w.scene.fluid->viscosity / w.scene.fluid->density : 0;
    u = std::max(u, std::sqrt(a * H));
    if (nu > 0) u = std::max(u, a * H * H / nu);
  }
  lim.max_speed = 100 * std::max(u, 1e-6);
  lim.max_density_error = 0.1;
  lim.min_dt = 1e-4 * dt0;
  lim.escape_margin = std::max(w.disc.dx, w.disc.dy);
  lim.exchange_layer = w.open.empty() ? 0 : 2 * w.disc.h;
  lim.max_exchange_density_error = 2 * lim.max_density_error;
  return lim;
}

bool inExchangeLayer(const World& w, const Vec2& x, Real layer) {
  for (const OpenBoundary& ob : w.open)
    if (const Real xi = ob.frame().xi(x); xi >= 0 && xi < layer) return true;
  return false;
}

Real exchangeLayerDensityError(const World& w, Real layer) {
  const ParticleSet& ps = w.ps;
  Real worst = 0;
  if (w.open.empty()) return worst;
  for (Index i = 0; i < ps.n_real; ++i)
    if (ps.kind[i] == Kind::fluid && inExchangeLayer(w, ps.x[i], layer))
      worst = std::max(worst, std::abs(ps.rho[i] / w.disc.rho0 - 1));
  return worst;
}

std::optional<Diagnosis> checkStability(const World& w, Real dt, const StabilityLimits& lim) {
  const ParticleSet& ps = w.ps;
  const Index n = ps.n_real;
  std::vector<Real> value(n, 0);
  Offenders nan, fast, escaped, dense;
  const Real L = w.scene.domain.length, H = w.scene.domain.height, e = lim.escape_margin;
  const Real rho0 = w.disc.rho0;
  for (Index i = 0; i < n; ++i) {
    const bool finite = ps.x[i].allFinite() && ps.v[i].allFinite() && std::isfinite(ps.p[i]) &&
                        std::isfinite(ps.rho[i]);
    if (!finite) {
      nan.add(1, i);
      continue;
    }
    if (ps.kind[i] != Kind::fluid) continue;
    const Real speed = ps.v[i].norm();
    if (speed > lim.max_speed) fast.add(speed, i);
    const Vec2& x = ps.x[i];
    const Real out = std::max({-x.x(), x.x() - L, -x.y(), x.y() - H, 0.0});
    if (out > e) escaped.add(out, i);
    const Real derr = std::abs(ps.rho[i] / rho0 - 1);
    const Real allowed = lim.exchange_layer > 0 && inExchangeLayer(w, x, lim.exchange_layer)
                             ? lim.max_exchange_density_error
                             : lim.max_density_error;
    if (derr > allowed) dense.add(derr, i);
    value[i] = speed;
  }
  auto fill = [&](Offenders& o, auto f) {
    for (auto& [bad, i] : o.list) value[i] = f(i, bad);
  };
  std::ostringstream lim_s;
  if (!nan.empty()) {
    fill(nan, [](Index, Real) { return std::nan(""); });
    return nan.make(w, "nan", "finite position, velocity, pressure and density",
                    "non-finite values appeared", value);
  }
  if (!fast.empty()) {
    fill(fast, [](Index, Real b) { return b; });
    lim_s << "|u| <= " << lim.max_speed << " m/s (100x the scene's velocity scale)";
    return fast.make(w, "velocity_blowup", lim_s.str(), "fluid velocity blew up", value);
  }
  if (!escaped.empty()) {
    fill(escaped, [](Index, Real b) { return b; });
    lim_s << "fluid within " << e << " m of the channel [0, " << L << "] x [0, " << H << "]";
    return escaped.make(w, "left_domain", lim_s.str(), "fluid particles left the channel", value);
  }
  if (!dense.empty()) {
    fill(dense, [](Index, Real b) { return b; });
    lim_s << "|rho/rho0 - 1| <= " << lim.max_density_error;
    if (lim.exchange_layer > 0)
      lim_s << " (" << lim.max_exchange_density_error << " within " << lim.exchange_layer
            << " m of an open side)";
    return dense.make(w, "density_drift", lim_s.str(), "fluid density drifted", value);
  }
  if (dt < lim.min_dt) {
    Diagnosis d;
    d.reason = "time_step_collapse";
    lim_s << "dt >= " << lim.min_dt << " s";
    d.limit = lim_s.str();
    d.message = "the stable time step collapsed to " + std::to_string(dt) + " s";
    d.step = w.step;
    d.time = w.t;
    return d;
  }
  return std::nullopt;
}

}  // namespace mitralsph
