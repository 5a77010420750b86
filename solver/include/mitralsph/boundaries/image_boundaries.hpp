#pragma once
// Sides that act through image particles: periodic pairs (copies shifted by the period) and
// symmetry lines (mirror particles: position and normal velocity reflected, tangential
// velocity, pressure and density copied; Cummins & Rudman 1999). Images are rebuilt every
// step after the real particles move; each points at its real owner.
#include <vector>

#include "mitralsph/boundaries/side_frame.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

class ImageBoundaries {
 public:
  ImageBoundaries(const Domain& domain, Real reach);
  // Appends the images of every particle within `reach` of a periodic or symmetry side.
  // Periodic x first, then periodic y (so corners get copies of copies), then mirrors.
  void build(ParticleSet& ps) const;
  // Wraps real particles that crossed a periodic side and reflects fluid particles that
  // crossed a symmetry line back into the domain.
  void wrapReal(ParticleSet& ps) const;
  bool periodicX() const { return periodic_x_; }
  bool periodicY() const { return periodic_y_; }
  bool any() const { return periodic_x_ || periodic_y_ || !mirrors_.empty(); }

 private:
  Domain domain_;
  Real reach_;
  bool periodic_x_ = false, periodic_y_ = false;
  std::vector<SideFrame> mirrors_;
};

}  // namespace mitralsph
