#include "mitralsph/materials/saint_venant_kirchhoff.hpp"

namespace mitralsph {

namespace {

struct PiolaKirchhoff2 {
  Mat2 S;     // in plane
  Real S_zz;  // lambda tr(E): the plane-strain constraint E_zz = 0 keeps it
};

PiolaKirchhoff2 secondPiolaKirchhoff(const Mat2& F, const ElasticModuli& e) {
  const Real lambda = e.K - 2 * e.G / 3;
  const Mat2 E = 0.5 * (F.transpose() * F - Mat2::Identity());
  const Real trE = E.trace();
  return {lambda * trE * Mat2::Identity() + 2 * e.G * E, lambda * trE};
}

}  // namespace

Mat2 firstPiolaKirchhoff(const Mat2& F, const ElasticModuli& e) {
  return F * secondPiolaKirchhoff(F, e).S;
}

CauchyParts cauchyParts(const Mat2& F, const ElasticModuli& e) {
  const PiolaKirchhoff2 pk = secondPiolaKirchhoff(F, e);
  const Real J = F.determinant();
  const Mat2 sigma = F * pk.S * F.transpose() / J;
  const Real sigma_zz = pk.S_zz / J;
  CauchyParts c;
  c.p = -(sigma.trace() + sigma_zz) / 3;
  c.S = {sigma(0, 0) + c.p, sigma(0, 1), sigma(1, 1) + c.p, sigma_zz + c.p};
  return c;
}

}  // namespace mitralsph
