#include "mitralsph/boundaries/image_boundaries.hpp"

namespace mitralsph {

ImageBoundaries::ImageBoundaries(const Domain& domain, Real reach)
    : domain_(domain), reach_(reach) {
  periodic_x_ = domain.left.type == Side::Type::periodic;
  periodic_y_ = domain.bottom.type == Side::Type::periodic;
  for (SideId s : kAllSides)
    if (sideOf(domain, s).type == Side::Type::symmetry) mirrors_.push_back(sideFrame(domain, s));
}

void ImageBoundaries::build(ParticleSet& ps) const {
  auto periodicPass = [&](int axis, Real period) {
    const Index n = ps.size();
    for (Index i = 0; i < n; ++i) {
      const Real c = ps.x[i][axis];
      Vec2 shift = Vec2::Zero();
      if (c < reach_) {
        shift[axis] = period;
        ps.addImage(i, ps.x[i] + shift, Vec2(1, 1));
      }
      if (c > period - reach_) {
        shift[axis] = -period;
        ps.addImage(i, ps.x[i] + shift, Vec2(1, 1));
      }
    }
  };
  if (periodic_x_) periodicPass(0, domain_.length);
  if (periodic_y_) periodicPass(1, domain_.height);
  for (const SideFrame& f : mirrors_) {
    const Index n = ps.size();
    for (Index i = 0; i < n; ++i) {
      const Real xi = f.xi(ps.x[i]);
      if (xi < 0 || xi >= reach_) continue;
      // Reflection across an axis-aligned line flips the normal component.
      ps.addImage(i, f.mirrorPoint(ps.x[i]), Vec2(1, 1) - 2 * f.n.cwiseAbs());
    }
  }
}

void ImageBoundaries::wrapReal(ParticleSet& ps) const {
  for (Index i = 0; i < ps.n_real; ++i) {
    Vec2& x = ps.x[i];
    if (periodic_x_) {
      if (x.x() < 0) x.x() += domain_.length;
      if (x.x() >= domain_.length) x.x() -= domain_.length;
    }
    if (periodic_y_) {
      if (x.y() < 0) x.y() += domain_.height;
      if (x.y() >= domain_.height) x.y() -= domain_.height;
    }
    if (ps.kind[i] != Kind::fluid) continue;
    for (const SideFrame& f : mirrors_) {
      if (f.xi(x) < 0) {
        x = f.mirrorPoint(x);
        ps.v[i] = f.mirrorVector(ps.v[i]);
      }
    }
  }
}

}  // namespace mitralsph
