#pragma once
// Structure-of-arrays particle storage. Indices [0, n_real) are real particles; indices
// [n_real, size()) are images (periodic copies and mirror particles) rebuilt every step,
// each pointing at the real particle it copies through `owner`.
#include <vector>

#include "mitralsph/core/types.hpp"
#include "mitralsph/particles/particle_kind.hpp"

namespace mitralsph {

struct ParticleSet {
  std::vector<Vec2> x;    // position (m)
  std::vector<Vec2> v;    // velocity (m/s)
  std::vector<Real> rho;  // density (kg/m^3)
  std::vector<Real> p;    // pressure (Pa)
  std::vector<Real> m;    // mass (kg per m of depth)
  std::vector<Kind> kind;
  std::vector<ParticleId> id;
  std::vector<Index> owner;  // real particle an entry stands for (itself when real)
  // Images are axis-aligned reflections and shifts of their owner: an image's vectors are
  // image_sign (component-wise, entries +-1) times the owner's. (1, 1) for real particles.
  std::vector<Vec2> image_sign;

  // Wall particles (Morris 1997): inward unit normal of the wall surface they belong to,
  // their depth below that surface, and the surface's velocity. Zero for other kinds.
  std::vector<Vec2> wall_normal;
  std::vector<Real> wall_depth;
  std::vector<Vec2> wall_velocity;
  std::vector<std::int16_t> body;  // index into scene bodies, -1 for none

  Index n_real = 0;

  Index size() const { return static_cast<Index>(x.size()); }
  bool isImage(Index i) const { return i >= n_real; }

  // Appends one real particle (call only while there are no images).
  Index add(Kind k, const Vec2& pos, const Vec2& vel, Real mass, Real density, ParticleId pid);
  // Appends an image of real-or-image particle `src` at `pos`, reflected by `sign`.
  Index addImage(Index src, const Vec2& pos, const Vec2& sign);
  // Copies the owners' values to the images: vectors reflected by image_sign.
  void syncImages(std::vector<Vec2>& a) const;
  void syncImages(std::vector<Real>& a) const;
  void dropImages();
  // Removes real particles flagged in `remove` (size n_real), keeping order. No images.
  void removeReal(const std::vector<char>& remove);
  // Reorders real particles by `order` (a permutation of [0, n_real)). No images.
  void permute(const std::vector<Index>& order);
  void reserve(std::size_t n);
};

}  // namespace mitralsph
