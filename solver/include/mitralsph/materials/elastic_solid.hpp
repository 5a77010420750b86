#pragma once
// Linear elastic solid in rate form (paper Eqs. 4-7; Gray, Monaghan & Swift 2001), plane
// strain: the deviatoric stress S keeps its out-of-plane component S_zz (so that
// S_xx + S_yy + S_zz = 0) and the strain rate has eps_zz = 0.
#include <Eigen/Dense>
#include <cmath>

#include "mitralsph/core/types.hpp"
#include "mitralsph/scene/scene.hpp"

namespace mitralsph {

using Mat2 = Eigen::Matrix<Real, 2, 2>;

// Deviatoric stress in plane strain (Pa). The order matches the HDF5 `stress` columns.
struct Stress4 {
  Real xx = 0, xy = 0, yy = 0, zz = 0;
  Real trace() const { return xx + yy + zz; }
  // sqrt(S:S) over the full 3x3 tensor (S_xy counted twice).
  Real norm() const { return std::sqrt(xx * xx + yy * yy + zz * zz + 2 * xy * xy); }
  Mat2 inPlane() const { return (Mat2() << xx, xy, xy, yy).finished(); }
};

// Moduli of a material: shear G, bulk K = 2G(1+nu)/(3(1-2nu)) (infinite for nu = 0.5).
struct ElasticModuli {
  Real G = 0, K = 0, rho0 = 0;
  // Speed of the fastest (longitudinal) wave: sqrt((K + 4G/3) / rho0), Gray et al. 2001.
  Real waveSpeed() const { return std::sqrt((K + 4 * G / 3) / rho0); }
};
ElasticModuli elasticModuli(const Material& m);

// Jaumann rate of S (Eq. 5) for the velocity gradient L (L_ij = du_i/dx_j):
// dS/dt = 2G (eps_dot - tr(eps_dot)/3 I) + omega S - S omega, eps_dot and omega from Eqs. 6-7.
// (Eq. 5's S^ik w^jk + w^ik S^kj is S w^T + w S = w S - S w.)
Stress4 jaumannRate(const Stress4& S, const Mat2& L, Real G);

// One step of Eq. 5, objective for any dt: the spin part is integrated as a rotation (the
// Hughes & Winget 1980 midpoint rotation Q = (I - w dt/2)^-1 (I + w dt/2), exactly orthogonal),
// the deformation part explicitly: S' = Q S Q^T + 2G dt dev(eps_dot). A rigid rotation keeps
// |S| and the principal stresses exactly; an explicit Euler step of Eq. 5 would grow |S| by
// (1 + (w dt)^2) per step. Agrees with Eq. 5 to first order in dt.
Stress4 updateStress(const Stress4& S, const Mat2& L, Real G, Real dt);

// Pressure of a compressible solid from its density (p = K (rho/rho0 - 1)).
inline Real solidPressure(const ElasticModuli& e, Real rho) {
  return e.K * (rho / e.rho0 - 1);
}

}  // namespace mitralsph

namespace mitralsph {

// Monaghan (2000) / Gray et al. (2001) artificial stress of one particle: in the principal
// frame of sigma (tension positive), R' = -eps sigma' / rho^2 for each tensile principal
// stress and 0 for compressive ones, rotated back. eps = 0 gives R = 0.
Mat2 artificialStress(const Mat2& sigma, Real rho, Real eps);

}  // namespace mitralsph
