#pragma once
// The pressure Poisson equation of the projection (paper Eq. 22), discretised with the
// Laplacian of Eq. 13 (Cummins & Rudman 1999; its density mean rho_a rho_b, pair_weights.hpp)
// and solved as one sparse linear system:
//   fluid a:   sum_b k_ab (P_a - P_b) = -(rho0 - rho*_a) / (rho0 dt^2),
//              k_ab = -2 m_b (r_ab . grad W_ab) / (rho_a rho_b (r_ab^2 + eta^2)) > 0;
//   wall and inlet-buffer w (pressure extrapolated from the fluid, Adami et al. 2012):
//              sum_f W_wf (P_w - P_f) = sum_f rho_f (g - a_w) . (x_w - x_f) W_wf;
//   outlet-buffer o (Dirichlet): P_o = p_out.
// Images stand for their owners. Without any Dirichlet row the pressure's free constant is
// fixed by pinning one fluid particle, then shifting to zero mean over the fluid.
// Solved by BiCGSTAB (the system is not symmetric), warm-started from the previous step's
// pressure, preconditioned by one V-cycle of smoothed-aggregation multigrid (default;
// amg_preconditioner.hpp) or by an incomplete LU factorisation (the solver before it, kept
// to measure against). Either is reused while the particle set keeps its size and order (a
// stale preconditioner costs iterations, never accuracy) and rebuilt when its iteration
// count has doubled. On the paper's case (17,254 unknowns): Jacobi ~1000
// iterations, incomplete LU 44 (0.12 s, its factorisation 0.24 s), multigrid 13 (0.05 s,
// its build 0.024 s).
#include <Eigen/Sparse>
#include <vector>

#include "mitralsph/linalg/amg_preconditioner.hpp"
#include "mitralsph/neighbors/neighbor_list.hpp"
#include "mitralsph/particles/particle_set.hpp"

namespace mitralsph {

struct FluidShield;

struct PressureInput {
  Real rho0 = 1000;
  Real dt = 0;
  Real eta2 = 0;
  Vec2 g = Vec2::Zero();  // body force at this step
  Real relaxation = 1;    // weight of the density error (rho0 - rho)
  // The share of the density error's mean over the fluid (its bias) kept in the source:
  // 0 drops it (the fluid's volume is then what the boundaries let in and out), 1 corrects it
  // whole as the rest (the paper's source; IsphScheme's with elastic bodies and open sides,
  // which are not balanced there), a share between relaxes the mean over 1 / share steps.
  Real bias_kept = 0;
  bool remove_source_mean = false;  // drop the whole source's mean over the fluid (open sides)
  const std::vector<Real>* drho = nullptr;       // Eq. 19 rate, per particle
  const std::vector<Real>* dirichlet = nullptr;  // per real particle; NaN where not fixed
  const std::vector<Vec2>* accel = nullptr;      // per real particle: boundary acceleration
  // Rest density per real particle where it differs from rho0 (an elastic body's material);
  // null: rho0 everywhere. Rows of elastic particles take no density-bias correction.
  const std::vector<Real>* rest_density = nullptr;
  // Per real particle, added to its rest density as the reference the density error is
  // measured from (SolidState::density_offset: the discretisation's error at t = 0); null:
  // none.
  const std::vector<Real>* density_offset = nullptr;
  // Fluid pairs across a thin body: left out of the Laplacian (dp/dn = 0 on each side).
  const FluidShield* shield = nullptr;
  // Per real particle, nonzero where an elastic particle is clamped: it never moves, so the
  // pressure gradient cannot correct its velocity; it takes a wall's extrapolation row.
  const std::vector<char>* clamped = nullptr;
  // Per real particle near a thin body: its side of the body's mid-surface (continued into
  // the clamp and the wall below the root; sideOfSurfacesWithRoot). An extrapolation row
  // takes only the real particles on its own side: without this the clamp's and the wall's
  // particles under the leaflet's root averaged the pressure of both sides, and the
  // upstream side's pressure pushed the fluid behind the root away from it (a 10% density
  // void at t = 0.03 s in the paper's case at 0.667 mm).
  const std::vector<signed char>* side = nullptr;
};

struct PressureStats {
  int iterations = 0;
  double error = 0;  // relative residual
  bool converged = false;
  long unknowns = 0, nonzeros = 0;
};

class PressureSolver {
 public:
  enum class Preconditioner { multigrid, ilu };
  PressureSolver();
  void setTolerance(double tol) { tolerance_ = tol; }
  void setPreconditioner(Preconditioner p) {
    preconditioner_ = p;
    have_preconditioner_ = false;
  }
  // Assembles and solves; writes P into ps.p for real particles and their images.
  // `same_layout`: the unknowns are the same particles in the same order as last time.
  PressureStats solve(ParticleSet& ps, const NeighborList& nl, const PressureInput& in,
                      bool same_layout);
  std::size_t memoryBytes() const;

 private:
  void assemble(const ParticleSet& ps, const NeighborList& nl, const PressureInput& in);
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> matrix() const;

  double tolerance_ = 1e-8;
  Preconditioner preconditioner_ = Preconditioner::multigrid;
  AmgPreconditioner amg_;
  int fresh_iterations_ = 0;  // iterations right after the last factorisation
  bool have_preconditioner_ = false;
  Eigen::IncompleteLUT<double> ilu_;
  int max_iterations_ = 2000;
  std::vector<int> outer_;
  std::vector<int> inner_;
  std::vector<double> values_;
  Eigen::VectorXd b_, x_;
  Index n_ = 0;  // unknowns of the last assembly
  bool pinned_ = false;
  double pin_source_ = 0;  // the pinned row's dropped source
};

}  // namespace mitralsph
