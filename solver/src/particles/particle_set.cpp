#include "mitralsph/particles/particle_set.hpp"

#include <cassert>

namespace mitralsph {

Index ParticleSet::add(Kind k, const Vec2& pos, const Vec2& vel, Real mass, Real density,
                       ParticleId pid) {
  assert(size() == n_real);
  x.push_back(pos);
  v.push_back(vel);
  rho.push_back(density);
  p.push_back(0);
  m.push_back(mass);
  kind.push_back(k);
  id.push_back(pid);
  owner.push_back(n_real);
  image_sign.push_back(Vec2(1, 1));
  wall_normal.push_back(Vec2::Zero());
  wall_depth.push_back(0);
  wall_velocity.push_back(Vec2::Zero());
  body.push_back(-1);
  return n_real++;
}

Index ParticleSet::addImage(Index src, const Vec2& pos, const Vec2& sign) {
  const Vec2 vel = sign.cwiseProduct(v[src]), normal = sign.cwiseProduct(wall_normal[src]);
  const Vec2 wall_vel = sign.cwiseProduct(wall_velocity[src]);
  image_sign.push_back(sign.cwiseProduct(image_sign[src]));
  x.push_back(pos);
  v.push_back(vel);
  rho.push_back(rho[src]);
  p.push_back(p[src]);
  m.push_back(m[src]);
  kind.push_back(kind[src]);
  id.push_back(id[src]);
  owner.push_back(owner[src]);
  wall_normal.push_back(normal);
  wall_depth.push_back(wall_depth[src]);
  wall_velocity.push_back(wall_vel);
  body.push_back(body[src]);
  return size() - 1;
}

template <class V>
static void truncate(V& vec, std::size_t n) {
  vec.resize(n);
}

void ParticleSet::dropImages() {
  const auto n = static_cast<std::size_t>(n_real);
  truncate(x, n), truncate(v, n), truncate(rho, n), truncate(p, n), truncate(m, n);
  truncate(kind, n), truncate(id, n), truncate(owner, n), truncate(wall_normal, n);
  truncate(wall_depth, n), truncate(wall_velocity, n), truncate(body, n);
  truncate(image_sign, n);
}

void ParticleSet::syncImages(std::vector<Vec2>& a) const {
  for (Index i = n_real; i < size(); ++i) a[i] = image_sign[i].cwiseProduct(a[owner[i]]);
}

void ParticleSet::syncImages(std::vector<Real>& a) const {
  for (Index i = n_real; i < size(); ++i) a[i] = a[owner[i]];
}

template <class V>
static void compact(V& vec, const std::vector<char>& remove) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < remove.size(); ++r)
    if (!remove[r]) vec[w++] = vec[r];
  vec.resize(w);
}

void ParticleSet::removeReal(const std::vector<char>& remove) {
  assert(size() == n_real && remove.size() == x.size());
  compact(x, remove), compact(v, remove), compact(rho, remove), compact(p, remove);
  compact(m, remove), compact(kind, remove), compact(id, remove), compact(wall_normal, remove);
  compact(wall_depth, remove), compact(wall_velocity, remove), compact(body, remove);
  n_real = static_cast<Index>(x.size());
  owner.resize(x.size());
  image_sign.assign(x.size(), Vec2(1, 1));
  for (Index i = 0; i < n_real; ++i) owner[i] = i;
}

template <class V>
static void applyOrder(V& vec, const std::vector<Index>& order, V& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = vec[order[k]];
  vec.swap(scratch);
}

void ParticleSet::permute(const std::vector<Index>& order) {
  assert(size() == n_real && order.size() == x.size());
  {
    std::vector<Vec2> s;
    applyOrder(x, order, s), applyOrder(v, order, s), applyOrder(wall_normal, order, s);
    applyOrder(wall_velocity, order, s);
  }
  {
    std::vector<Real> s;
    applyOrder(rho, order, s), applyOrder(p, order, s), applyOrder(m, order, s);
    applyOrder(wall_depth, order, s);
  }
  std::vector<Kind> sk;
  applyOrder(kind, order, sk);
  std::vector<ParticleId> si;
  applyOrder(id, order, si);
  std::vector<std::int16_t> sb;
  applyOrder(body, order, sb);
}

void ParticleSet::reserve(std::size_t n) {
  x.reserve(n), v.reserve(n), rho.reserve(n), p.reserve(n), m.reserve(n), kind.reserve(n);
  id.reserve(n), owner.reserve(n), wall_normal.reserve(n), wall_depth.reserve(n);
  wall_velocity.reserve(n), body.reserve(n), image_sign.reserve(n);
}

}  // namespace mitralsph
