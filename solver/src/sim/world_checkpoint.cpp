#include "mitralsph/sim/world_checkpoint.hpp"

#include <stdexcept>

namespace mitralsph {

namespace {

constexpr int kCheckpointVersion = 1;

void putVec(CheckpointData& cp, const std::string& name, const std::vector<Vec2>& v, Index n) {
  auto& out = cp.reals[name];
  out.resize(2 * n);
  for (Index i = 0; i < n; ++i) out[2 * i] = v[i].x(), out[2 * i + 1] = v[i].y();
}

void getVec(const CheckpointData& cp, const std::string& name, std::vector<Vec2>& v, Index n) {
  const auto& in = cp.reals.at(name);
  if (in.size() != static_cast<std::size_t>(2 * n))
    throw std::runtime_error("checkpoint: array '" + name + "' has the wrong size");
  v.resize(n);
  for (Index i = 0; i < n; ++i) v[i] = Vec2(in[2 * i], in[2 * i + 1]);
}

}  // namespace

CheckpointData snapshotWorld(const World& w) {
  const ParticleSet& ps = w.ps;
  const Index n = ps.n_real;
  CheckpointData cp;
  cp.meta["version"] = kCheckpointVersion;
  cp.meta["t"] = w.t;
  cp.meta["step"] = w.step;
  cp.meta["next_id"] = w.next_id;
  cp.meta["leaflet_crossings"] = w.leaflet_crossings;
  cp.meta["leaflet_put_back"] = w.leaflet_put_back;
  cp.meta["solid_substeps"] = w.solid_substeps;
  cp.meta["exchange_density_peak"] = w.exchange_density_peak;
  cp.meta["particles"] = n;
  putVec(cp, "x", ps.x, n);
  putVec(cp, "v", ps.v, n);
  putVec(cp, "wall_normal", ps.wall_normal, n);
  putVec(cp, "wall_velocity", ps.wall_velocity, n);
  cp.reals["rho"].assign(ps.rho.begin(), ps.rho.begin() + n);
  cp.reals["p"].assign(ps.p.begin(), ps.p.begin() + n);  // the pressure solver's warm start
  cp.reals["m"].assign(ps.m.begin(), ps.m.begin() + n);
  cp.reals["wall_depth"].assign(ps.wall_depth.begin(), ps.wall_depth.begin() + n);
  auto& kind = cp.ints["kind"];
  auto& body = cp.ints["body"];
  for (Index i = 0; i < n; ++i) kind.push_back(static_cast<std::int64_t>(ps.kind[i]));
  for (Index i = 0; i < n; ++i) body.push_back(ps.body[i]);
  cp.ints["id"].assign(ps.id.begin(), ps.id.begin() + n);
  for (std::size_t b = 0; b < w.open.size(); ++b)
    cp.reals["open_boundary_" + std::to_string(b)] = w.open[b].state();
  if (!w.solid.empty()) {  // the elastic bodies' stress history and reference state
    auto& S = cp.reals["solid_stress"];
    for (Index i = 0; i < n; ++i) {
      const Stress4& s = w.solid.S[i];
      S.insert(S.end(), {s.xx, s.xy, s.yy, s.zz});
    }
    putVec(cp, "solid_x0", w.solid.x0, n);
    cp.ints["solid_clamped"].assign(w.solid.clamped.begin(), w.solid.clamped.begin() + n);
    cp.ints["solid_column"].assign(w.solid.column.begin(), w.solid.column.begin() + n);
    putVec(cp, "solid_v_end", w.solid.v_end, n);
    cp.reals["solid_density_offset"].assign(w.solid.density_offset.begin(),
                                            w.solid.density_offset.begin() + n);
  }
  return cp;
}

void restoreWorld(World& w, const CheckpointData& cp) {
  if (cp.meta.value("version", 0) != kCheckpointVersion)
    throw std::runtime_error("checkpoint: unsupported version");
  ParticleSet& ps = w.ps;
  const Index n = cp.meta.at("particles").get<Index>();
  ps.dropImages();
  ps.n_real = n;
  getVec(cp, "x", ps.x, n);
  getVec(cp, "v", ps.v, n);
  getVec(cp, "wall_normal", ps.wall_normal, n);
  getVec(cp, "wall_velocity", ps.wall_velocity, n);
  ps.rho = cp.reals.at("rho");
  ps.p = cp.reals.at("p");
  ps.m = cp.reals.at("m");
  ps.wall_depth = cp.reals.at("wall_depth");
  ps.id = cp.ints.at("id");
  ps.kind.resize(n);
  ps.body.resize(n);
  for (Index i = 0; i < n; ++i) {
    ps.kind[i] = static_cast<Kind>(cp.ints.at("kind")[i]);
    ps.body[i] = static_cast<std::int16_t>(cp.ints.at("body")[i]);
  }
  ps.owner.resize(n);
  ps.image_sign.assign(n, Vec2(1, 1));
  for (Index i = 0; i < n; ++i) ps.owner[i] = i;
  for (std::size_t b = 0; b < w.open.size(); ++b)
    w.open[b].setState(cp.reals.at("open_boundary_" + std::to_string(b)));
  w.solid = SolidState{};
  if (cp.reals.count("solid_stress")) {
    const auto& S = cp.reals.at("solid_stress");
    if (S.size() != static_cast<std::size_t>(4 * n))
      throw std::runtime_error("checkpoint: array 'solid_stress' has the wrong size");
    w.solid.S.resize(n);
    for (Index i = 0; i < n; ++i)
      w.solid.S[i] = {S[4 * i], S[4 * i + 1], S[4 * i + 2], S[4 * i + 3]};
    getVec(cp, "solid_x0", w.solid.x0, n);
    const auto& c = cp.ints.at("solid_clamped");
    w.solid.clamped.assign(c.begin(), c.end());
    const auto& col = cp.ints.at("solid_column");
    w.solid.column.assign(col.begin(), col.end());
    getVec(cp, "solid_v_end", w.solid.v_end, n);
    // (absent from checkpoints written before it: no offset, the density error as it was)
    w.solid.density_offset.assign(n, 0);
    if (auto it = cp.reals.find("solid_density_offset"); it != cp.reals.end()) {
      if (it->second.size() != static_cast<std::size_t>(n))
        throw std::runtime_error("checkpoint: array 'solid_density_offset' has the wrong size");
      w.solid.density_offset = it->second;
    }
  }
  w.t = cp.meta.at("t").get<Real>();
  w.step = cp.meta.at("step").get<long>();
  w.next_id = cp.meta.at("next_id").get<ParticleId>();
  w.leaflet_crossings = cp.meta.value("leaflet_crossings", 0L);
  w.leaflet_put_back = cp.meta.value("leaflet_put_back", 0L);
  w.solid_substeps = cp.meta.value("solid_substeps", 0L);
  w.exchange_density_peak = cp.meta.value("exchange_density_peak", 0.0);
}

}  // namespace mitralsph
