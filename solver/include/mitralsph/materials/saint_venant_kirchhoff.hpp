#pragma once
// St Venant-Kirchhoff solid in plane strain, the material law of the total-Lagrangian
// formulation: the second Piola-Kirchhoff stress is linear in the Green-Lagrange strain,
//   E = (F^T F - I) / 2,   S = lambda tr(E) I + 2 G E,   P = F S   (first Piola-Kirchhoff),
// with lambda = K - 2G/3 and E_zz = 0 (F_zz = 1). For small strains it is the linear elastic
// solid of elastic_solid.hpp; unlike a rate form it needs no objective stress rate, since E
// is invariant under rotations of the deformed state.
#include "mitralsph/materials/elastic_solid.hpp"

namespace mitralsph {

// First Piola-Kirchhoff stress P = F S(E) (in plane).
Mat2 firstPiolaKirchhoff(const Mat2& F, const ElasticModuli& e);

// The Cauchy stress sigma = P F^T / J (J = det F) of the same state, as the pressure
// p = -tr(sigma)/3 and deviatoric stress the output and the stability checks read; the
// out-of-plane sigma_zz = lambda tr(E) / J.
struct CauchyParts {
  Real p = 0;
  Stress4 S;
};
CauchyParts cauchyParts(const Mat2& F, const ElasticModuli& e);

}  // namespace mitralsph
