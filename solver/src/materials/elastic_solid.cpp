#include "mitralsph/materials/elastic_solid.hpp"

#include <limits>

namespace mitralsph {

ElasticModuli elasticModuli(const Material& m) {
  ElasticModuli e;
  e.G = m.shear_modulus;
  e.rho0 = m.density;
  const Real nu = m.poisson_ratio;
  e.K = nu < 0.5 ? 2 * m.shear_modulus * (1 + nu) / (3 * (1 - 2 * nu))
                 : std::numeric_limits<Real>::infinity();
  return e;
}

namespace {

// 2G dev(eps_dot) in plane strain, eps_dot_zz = 0 (Eq. 5's first term).
Stress4 deviatoricRate(const Mat2& L, Real G) {
  const Real exx = L(0, 0), eyy = L(1, 1), exy = 0.5 * (L(0, 1) + L(1, 0));
  const Real third = (exx + eyy) / 3;
  return {2 * G * (exx - third), 2 * G * exy, 2 * G * (eyy - third), 2 * G * (0 - third)};
}

}  // namespace

Stress4 jaumannRate(const Stress4& S, const Mat2& L, Real G) {
  Stress4 r = deviatoricRate(L, G);
  const Mat2 w = 0.5 * (L - L.transpose());  // Eq. 7
  const Mat2 s = S.inPlane();
  const Mat2 spin = w * s - s * w;  // symmetric; zz is untouched by an in-plane spin
  r.xx += spin(0, 0), r.xy += spin(0, 1), r.yy += spin(1, 1);
  return r;
}

Stress4 updateStress(const Stress4& S, const Mat2& L, Real G, Real dt) {
  const Mat2 w = 0.5 * (L - L.transpose());
  const Mat2 I = Mat2::Identity();
  const Mat2 Q = (I - 0.5 * dt * w).inverse() * (I + 0.5 * dt * w);
  const Mat2 s = Q * S.inPlane() * Q.transpose();
  const Stress4 d = deviatoricRate(L, G);
  return {s(0, 0) + dt * d.xx, 0.5 * (s(0, 1) + s(1, 0)) + dt * d.xy, s(1, 1) + dt * d.yy,
          S.zz + dt * d.zz};
}

}  // namespace mitralsph

namespace mitralsph {

Mat2 artificialStress(const Mat2& sigma, Real rho, Real eps) {
  if (eps == 0) return Mat2::Zero();
  // Principal axes at theta = atan2(2 sxy, sxx - syy) / 2, from the double angle without
  // trigonometry (cos^2, sin^2 and cos sin of theta are all the rotation needs; the sub-steps
  // call this for every solid particle thousands of times per fluid step).
  const Real sxx = sigma(0, 0), syy = sigma(1, 1), sxy = 0.5 * (sigma(0, 1) + sigma(1, 0));
  const Real mean = 0.5 * (sxx + syy), half = 0.5 * (sxx - syy);
  const Real radius = std::sqrt(half * half + sxy * sxy);
  const Real cos2 = radius > 0 ? half / radius : 1, sin2 = radius > 0 ? sxy / radius : 0;
  const Real cc = 0.5 * (1 + cos2), ss = 0.5 * (1 - cos2), cs = 0.5 * sin2;
  const Real p1 = mean + radius, p2 = mean - radius;  // along (c, s) and (-s, c)
  const Real k = -eps / (rho * rho);
  const Real r1 = p1 > 0 ? k * p1 : 0, r2 = p2 > 0 ? k * p2 : 0;
  Mat2 R;
  R(0, 0) = cc * r1 + ss * r2;
  R(1, 1) = ss * r1 + cc * r2;
  R(0, 1) = R(1, 0) = cs * (r1 - r2);
  return R;
}

}  // namespace mitralsph
