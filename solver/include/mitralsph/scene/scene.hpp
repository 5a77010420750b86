#pragma once
// The scene: every job parameter, as plain structs filled from the JSON scene
// (api/scene.schema.json). SI units. Filled by sceneFromJson() after validateScene().
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mitralsph/core/types.hpp"

namespace mitralsph {

// value(t) = mean + amplitude * f(t); f = 1 (constant), sin(2 pi t / T) (sine),
// (1 - cos(pi t / T)) / 2 until t = T and 1 after (ramp). Scalars use x() only.
struct Waveform {
  enum class Shape { constant, sine, ramp };
  Vec2 amplitude = Vec2::Zero();
  Vec2 mean = Vec2::Zero();
  Shape shape = Shape::constant;
  Real period = 1.0;

  Real factor(Real t) const;  // f(t)
  Vec2 at(Real t) const { return mean + amplitude * factor(t); }
  Real scalarAt(Real t) const { return at(t).x(); }
  // Upper bound of |value| over all t (for time-step sizing).
  Real maxMagnitude() const;
};

struct Domain;

// The fluid's velocity at t = 0: rest, uniform, or the Taylor-Green vortex on a square
// periodic box of side L: u = -U cos(2 pi x/L) sin(2 pi y/L), v = U sin(2 pi x/L) cos(2 pi y/L).
struct InitialVelocity {
  enum class Type { rest, uniform, taylor_green };
  Type type = Type::rest;
  Vec2 value = Vec2::Zero();  // uniform
  Real amplitude = 0;         // taylor_green: U
  Vec2 at(const Vec2& x, const Domain& domain) const;
  Real maxSpeed() const { return type == Type::uniform ? value.norm() : std::abs(amplitude); }
};

struct Fluid {
  Real density = 1056.0;
  Real viscosity = 4e-3;  // dynamic, Pa s
  InitialVelocity initial_velocity;
};

struct Side {
  enum class Type { wall, symmetry, inlet, outlet, periodic };
  enum class Profile { uniform, parabolic };
  Type type = Type::wall;
  Real wall_velocity = 0.0;            // wall: tangential, +x for bottom/top, +y for left/right
  Profile profile = Profile::uniform;  // inlet
  Waveform velocity;                   // inlet: normal velocity into the domain
  // inlet: a sponge layer of this width inside the side (0: none), whose rate rises to
  // sponge_rate (1/s) at the side (OpenBoundary::sponge).
  Real sponge_width = 0.0;
  Real sponge_rate = 50.0;
  Real pressure = 0.0;  // outlet
};

struct Domain {
  Real length = 0.19;
  Real height = 0.02;
  Side left, right, bottom, top;
};

struct Shape {
  enum class Type { rectangle, circle, polygon };
  Type type = Type::rectangle;
  Vec2 min = Vec2::Zero(), max = Vec2::Zero();  // rectangle
  Vec2 center = Vec2::Zero();                   // circle
  Real radius = 0.0;
  std::vector<Vec2> points;  // polygon, either orientation

  bool contains(const Vec2& p) const;
  // Signed distance to the boundary: negative inside, positive outside.
  Real signedDistance(const Vec2& p) const;
  // Unit outward normal at the boundary point nearest to p.
  Vec2 outwardNormal(const Vec2& p) const;
  void bounds(Vec2& lo, Vec2& hi) const;
};

struct Material {
  // updated_lagrangian: the paper's rate form (Jaumann stress, current neighbours, Bonet-Lok
  // correction); total_lagrangian: St Venant-Kirchhoff on the reference configuration with a
  // second-order gradient (solid-only scenes for now).
  enum class Formulation { updated_lagrangian, total_lagrangian };
  Real density = 1056.0;
  Real shear_modulus = 1.2e6;
  Real poisson_ratio = 0.5;      // 0.5: incompressible, pressure from the projection
  Real artificial_stress = 0.3;  // Monaghan/Gray epsilon; 0 turns it off (updated_lagrangian)
  Formulation formulation = Formulation::updated_lagrangian;
};

struct Body {
  enum class Kind { wall, elastic };
  std::string name;
  Kind kind = Kind::wall;
  Shape shape;
  std::optional<Material> material;  // elastic only
  std::optional<Shape> clamp;
  std::optional<Real> dx;  // own particle spacing; default: the fluid's
};

struct Resolution {
  Real dx = 5e-4;
};

struct TimeSettings {
  Real end = 1.0;
  Real output_interval = 0.01;
  Real cfl = 0.2;
};

struct Method {
  // isph: the paper's projection; wcsph: weakly compressible (linear equation of state,
  // delta-SPH density diffusion), the scheme most SPH codes use.
  enum class Scheme { isph, wcsph };
  enum class Kernel { cubic_spline, wendland_c2 };
  Scheme scheme = Scheme::isph;
  Kernel kernel = Kernel::cubic_spline;
  Real xsph_epsilon = 0.5;
  // Pressure gradient of the projection: the paper's symmetric form (Eq. 24) or the
  // difference form sum_b V_b (P_b - P_a) grad W_ab / rho_a, exact for a constant pressure.
  // The symmetric form turns the channel's background pressure into spurious forces where
  // buffer and fluid lattices meet; it blew up at t = 0.045 s on the paper's channel.
  enum class PressureGradient { symmetric, difference };
  PressureGradient pressure_gradient = PressureGradient::difference;
  Real shifting = 2;  // Lind et al. 2012 coefficient A; 0: off (the paper)
  // Weight of (rho0 - rho) in the PPE source per reference step (CFL 0.2; a shorter step takes
  // the share dt / dt_ref: IsphScheme); 1: the paper.
  Real density_relaxation = 1;
  // Elastic bodies in a fluid: sub-cycle the solid's explicit stress update inside each fluid
  // step (automatic), or step fluid and solid together at the solid's limit (off: one
  // pressure projection per solid step, the reference the sub-cycling is measured against).
  enum class SolidSubsteps { automatic, off };
  SolidSubsteps solid_substeps = SolidSubsteps::automatic;
  // Elastic bodies in a fluid: projection passes per fluid step. The projection sees the
  // solid move under the pressure gradient alone; each pass after the first restarts the
  // solid's sub-steps with the projection told the velocity the last ones produced. 1: the
  // paper's single projection. Default 2 (the paper's case at 0.5 mm ran from 0.0525 s to
  // past 0.06 s before its density drifted; see README).
  int coupling_passes = 2;
  // Elastic bodies in a fluid: a fluid particle that a step leaves inside a thin body or
  // behind it is put back on the body's face on its own side (boundaries/leaflet_guard.hpp:
  // keepFluidOutOfBodies). false: the projection alone keeps the fluid out (the paper).
  bool no_penetration = true;
  // isph: preconditioner of the pressure equation's BiCGSTAB: smoothed-aggregation multigrid
  // (its iterations stay nearly flat as the particle count grows) or the incomplete LU of
  // the solver before it (kept to measure against).
  enum class PressureSolver { multigrid, ilu };
  PressureSolver pressure_solver = PressureSolver::multigrid;
  // wcsph: artificial sound speed c0 (m/s); 0 picks 10 U_ref from the scene's known speeds.
  Real sound_speed = 0;
  Real density_diffusion = 0.1;  // wcsph: delta of delta-SPH (Antuono et al. 2010)
  // Velocity damping rate c (1/s) of solid particles, du/dt += -c u: brings a quasi-static
  // run (a cantilever under a load) to rest. 0: none (dynamics).
  Real damping = 0;
};

// An observation point or line, sampled at every output frame (HDF5 /probes/NAME).
// point: pressure and velocity at `at`, kernel-interpolated over fluid particles
// (Shepard-normalised); section: the flow rate through the segment from -> to, m^2/s in 2D,
// positive along the segment's direction turned clockwise (+x for a section drawn upwards).
struct Probe {
  enum class Type { point, section };
  std::string name;
  Type type = Type::point;
  Vec2 at = Vec2::Zero();
  Vec2 from = Vec2::Zero(), to = Vec2::Zero();
};

struct Scene {
  std::optional<Fluid> fluid;  // null: solid-only scene
  Waveform body_force;
  Domain domain;
  std::vector<Body> bodies;
  Resolution resolution;
  TimeSettings time;
  Method method;
  std::vector<Probe> probes;
  nlohmann::json source;  // the full scene as run (defaults filled in)
};

}  // namespace mitralsph
