#pragma once
// Open sides (inlet and outlet) with buffer layers that create and remove particles, in both
// flow directions (the paper's sine inlet reverses for half of each period).
//
// The buffer is the strip -depth <= xi < 0 outside the side. Buffer particles move along the
// side's normal, each row (a lattice line along the side) with one speed: the prescribed
// inlet velocity, or at an outlet the normal velocity of the fluid next to the row
// (zero-gradient extrapolation), and are shifted along the side like the fluid
// (alongOpenSides). After each move:
//   fluid that crossed into the strip becomes buffer; buffer that crossed into the domain
//   becomes fluid (keeping its id); buffer that left the strip's far edge is removed;
//   and a row whose deepest particle is a spacing or more inside the far edge gets a new
//   particle one spacing behind it (so converted fluid, wherever it sits, is accounted for),
//   moved aside or a little back where that place is within 0.8 spacings of another.
// Pressure: an inlet's buffer extrapolates pressure from the fluid (like a wall); an
// outlet's buffer carries the prescribed pressure (a Dirichlet condition in the PPE).
#include <array>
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
  // Schemes call prepareOpenBoundaries() below, which also balances the outlets' flux.
  void prepare(ParticleSet& ps, Real t);
  // The flow rate into the domain through this side per unit depth (m^2/s): each row's
  // speed times its pitch, at the latest prepare().
  Real inflow() const;
  // Adds c to the normal speed of every row of an outlet and of its buffer particles.
  void shiftOutletSpeed(ParticleSet& ps, Real c);
  Real length() const { return frame_.length; }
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
  // An inlet's sponge layer (Side::sponge_width > 0): the fluid's velocity u (a velocity of
  // the step to t) within the layer relaxes towards the inlet's prescribed velocity at t,
  //   u <- (u + dt sigma u_in) / (1 + dt sigma),  sigma = rate (1 - xi / width)^2,
  // implicit, so any rate is stable. In the reversed half of the pulse the leaflet's jet
  // sends its vortices back to the inlet, where the fluid slid along the buffer's lattice at
  // 0.25-0.45 m/s and the run stopped (the default scene's second period); the layer damps
  // them before the side, as absorbing layers do at artificial boundaries.
  void sponge(const ParticleSet& ps, Real t, Real dt, std::vector<Vec2>& u) const;
  // Keeps the along-side part of a displacement of this side's buffer particles (its
  // shifting: along the side only, as the strip's far edge would push them out).
  void alongSide(const ParticleSet& ps, std::vector<Vec2>& d) const;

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
  std::vector<Real> row_speed_;            // each row's normal speed at the latest prepare()
  std::vector<Real> prev_speed_;           // and at the prepare() before it
  std::vector<Real> sum_, cnt_;            // scratch for the outlet's extrapolation
  std::vector<Real> deepest_;              // scratch: each row's deepest buffer particle
  std::vector<std::array<Real, 2>> near_;  // scratch: the strip's particles (xi, eta)
};

// Prepares every open side at time t, then shifts the outlets' zero-gradient speeds by one
// uniform amount c so that the flow rates into the domain sum to zero,
//   sum over sides of sum over rows (u_row * pitch) = 0,
// as they must for an incompressible fluid between walls that move only along themselves
// (an incompressible solid keeps its area too). An outlet copies the fluid's velocity of the
// step before while an inlet carries this step's, and without the shift that mismatch is a net
// source that the projection spreads over the channel as a uniform divergence (issue 2).
// Sides that are all outlets balance among themselves. `balance` false skips the shift: with
// elastic bodies, whose sub-stepped SPH solid does not keep its area exactly, the outlet is
// left to take up the difference (balanced, the paper's scene stopped with a density drift
// behind the leaflet's root at t = 0.0645 s; unbalanced it ran to 0.684 s).
void prepareOpenBoundaries(std::vector<OpenBoundary>& open, ParticleSet& ps, Real t, bool balance);

// The shifting of buffer particles (computeShiftingDisplacement with `buffers`), kept along
// each one's side: an outlet's strip holds the fluid that flowed out, and without shifting it
// slid past its neighbours and came back with pairs a fraction of a spacing apart when the
// flow reversed (the test resolution stopped at t = 1.642 s, at the outlet; with this and the
// inlet's sponge it runs its second period).
void alongOpenSides(const std::vector<OpenBoundary>& open, const ParticleSet& ps,
                    std::vector<Vec2>& d);

}  // namespace mitralsph
