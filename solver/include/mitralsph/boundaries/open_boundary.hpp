#pragma once
// Open sides (inlet and outlet) with buffer layers that create and remove particles, in both
// flow directions (the paper's sine inlet reverses for half of each period).
//
// The buffer is the strip -depth <= xi < 0 outside the side. Buffer particles move along the
// side's normal only, each row (a lattice line along the side) with one speed: the prescribed
// inlet velocity, or at an outlet the normal velocity of the fluid next to the row
// (zero-gradient extrapolation). After each move:
//   fluid that crossed into the strip becomes buffer; buffer that crossed into the domain
//   becomes fluid (keeping its id); buffer that left the strip's far edge is removed;
//   and a row whose deepest particle is a spacing or more inside the far edge gets a new
//   particle one spacing behind it (so converted fluid, wherever it sits, is accounted for).
// Pressure: an inlet's buffer extrapolates pressure from the fluid (like a wall); an
// outlet's buffer carries the prescribed pressure (a Dirichlet condition in the PPE).
#include <vector>

#include "mitralsph/boundaries/side_frame.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

class OpenBoundary {
 public:
  struct Lattice {
    Real dn;     // spacing along the normal
    Real dt;     // spacing along the side (row pitch)
    int layers;  // buffer depth in particles
    Real mass, density;
  };
  OpenBoundary(const Domain& domain, SideId side, const Lattice& lattice);

  Kind kind() const { return kind_; }
  SideId side() const { return frame_.id; }
  const SideFrame& frame() const { return frame_; }
  Real depth() const { return lattice_.dn * lattice_.layers; }
  bool isInlet() const { return kind_ == Kind::inlet_buffer; }
  Real outletPressure() const { return side_.pressure; }

  // Fills the strip with buffer particles at t = 0.
  void seed(ParticleSet& ps, ParticleId& next_id) const;
  // Sets the buffer particles' velocities at time t (before the step's operators).
  void prepare(ParticleSet& ps, Real t);
  // The normal acceleration of the inlet's buffer at t (for pressure extrapolation).
  Vec2 acceleration(const Vec2& x, Real t) const;
  // A new buffer particle: where, and its row's velocity (it moves with the row from its
  // first step on, or the row's spacing would open by half a step's travel).
  struct Spawn {
    Vec2 x, v;
  };
  // Converts, removes and spawns after particles have moved by dt. Marks removals in
  // `remove` (size n_real) and appends spawned particles to `spawned`.
  void exchange(ParticleSet& ps, Real dt, std::vector<char>& remove, std::vector<Spawn>& spawned);
  // The prescribed normal velocity at eta (inlet only).
  Real inletSpeed(Real eta, Real t) const;

  // Checkpoint state: each row's last two speeds.
  std::vector<Real> state() const;
  void setState(const std::vector<Real>& s);

 private:
  int rowOf(Real eta) const;
  Real profile(Real eta) const;

  Side side_;
  SideFrame frame_;
  Lattice lattice_;
  Kind kind_;
  bool wall_at_start_ = false, wall_at_end_ = false;
  int rows_ = 0;
  std::vector<Real> row_speed_;   // each row's normal speed at the latest prepare()
  std::vector<Real> prev_speed_;  // and at the prepare() before it
  std::vector<Real> sum_, cnt_;   // scratch for the outlet's extrapolation
  std::vector<Real> deepest_;     // scratch: each row's deepest buffer particle
};

}  // namespace mitralsph
