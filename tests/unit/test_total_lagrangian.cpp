// The total-Lagrangian solid's pieces: the St Venant-Kirchhoff law, the second-order reference
// gradient (exact for quadratic displacement fields, free surfaces and corners included) and
// the clamp's mirror points.
#include <gtest/gtest.h>

#include <cmath>

#include "mitralsph/boundaries/clamp_mirror.hpp"
#include "mitralsph/materials/saint_venant_kirchhoff.hpp"
#include "mitralsph/operators/total_lagrangian_operators.hpp"
#include "mitralsph/scene/scene_json.hpp"
#include "mitralsph/sim/simulation.hpp"

namespace mitralsph {
namespace {

ElasticModuli plateModuli() {
  Material m;
  m.density = 1000, m.shear_modulus = 2e6 / (2 * 1.3975), m.poisson_ratio = 0.3975;
  return elasticModuli(m);
}

TEST(SaintVenantKirchhoff, SmallStrainIsLinearPlaneStrainElasticity) {
  const ElasticModuli e = plateModuli();
  const Real lambda = e.K - 2 * e.G / 3, eps = 1e-7;
  const Mat2 grad = (Mat2() << 0.3, -0.2, 0.5, 0.1).finished() * eps;
  const Mat2 strain = 0.5 * (grad + grad.transpose());
  const Mat2 linear = lambda * strain.trace() * Mat2::Identity() + 2 * e.G * strain;
  const Mat2 P = firstPiolaKirchhoff(Mat2::Identity() + grad, e);
  EXPECT_LT((P - linear).norm(), 1e-6 * linear.norm());
  // Cauchy parts: sigma_zz = lambda tr(strain) (plane strain), p = -tr(sigma) / 3.
  const CauchyParts c = cauchyParts(Mat2::Identity() + grad, e);
  const Real p = -(linear.trace() + lambda * strain.trace()) / 3;
  EXPECT_NEAR(c.p, p, 1e-6 * std::abs(p));
  EXPECT_NEAR(c.S.xy, linear(0, 1), 1e-6 * linear.norm());
  EXPECT_NEAR(c.S.trace(), 0, 1e-9 * linear.norm());
}

TEST(SaintVenantKirchhoff, RigidRotationCarriesNoStress) {
  const ElasticModuli e = plateModuli();
  const Real a = 1.2;
  const Mat2 R = (Mat2() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a)).finished();
  EXPECT_LT(firstPiolaKirchhoff(R, e).norm(), 1e-9 * e.G);
  const CauchyParts c = cauchyParts(R, e);
  EXPECT_NEAR(c.p, 0, 1e-9 * e.G);
  EXPECT_NEAR(c.S.norm(), 0, 1e-9 * e.G);
}

// A 12 x 4 patch of a body's lattice (a plate four particles thick: every particle but the
// middle rows has a one-sided neighbourhood), clamped over its first 3 columns.
struct Patch {
  Scene scene;
  ParticleSet ps;
  SolidState sol;
  AnyKernel kernel = makeKernel(Method::Kernel::cubic_spline, 1.3 * kDx);
  std::vector<char> tl{1};
  static constexpr Real kDx = 1e-3;
  static constexpr int kNx = 12, kNy = 4, kClampColumns = 3;

  Patch() {
    Body b;
    b.name = "plate", b.kind = Body::Kind::elastic, b.material = Material{};
    b.material->density = 1000;
    b.shape.type = Shape::Type::rectangle;
    b.shape.min = Vec2(0, 0), b.shape.max = Vec2(kNx * kDx, kNy * kDx);
    b.clamp = Shape{};
    b.clamp->min = Vec2(0, -kDx), b.clamp->max = Vec2(kClampColumns * kDx, (kNy + 1) * kDx);
    scene.bodies.push_back(b);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const Vec2 x((i + 0.5) * kDx, (j + 0.5) * kDx);
        const Index k = ps.add(Kind::elastic, x, Vec2::Zero(), 1000 * kDx * kDx, 1000, j * kNx + i);
        ps.body[k] = 0;
        sol.x0.push_back(x);
        sol.clamped.push_back(b.clamp->contains(x));
      }
  }
};

TEST(ReferenceGradient, DeformationGradientIsExactForQuadraticDisplacement) {
  Patch p;
  p.sol.clamped.assign(p.ps.n_real, 0);  // no clamp: every displacement is the field's
  ReferenceGradient ref;
  buildReferenceGradient(p.scene, p.ps, p.sol, p.tl, p.kernel, ref);
  // u = (a X + b XY, c X^2 + d Y): bending's bilinear axial term included.
  for (Index i = 0; i < p.ps.n_real; ++i) {
    const Vec2& X = p.sol.x0[i];
    p.ps.x[i] = X + Vec2(2e-3 * X.x() + 3.0 * X.x() * X.y(), 2.0 * X.x() * X.x() + 1e-3 * X.y());
  }
  std::vector<Mat2> F;
  computeDeformationGradient(p.ps, p.sol, ref, F);
  for (Index i = 0; i < p.ps.n_real; ++i) {
    const Vec2& X = p.sol.x0[i];
    const Mat2 exact = Mat2::Identity() +
                       (Mat2() << 2e-3 + 3.0 * X.y(), 3.0 * X.x(), 4.0 * X.x(), 1e-3).finished();
    EXPECT_LT((F[i] - exact).norm(), 1e-9) << "particle " << i << " at " << X.transpose();
  }
}

TEST(ReferenceGradient, ClampedParticlesMirrorTheFreeDisplacementAcrossTheFace) {
  Patch p;
  ReferenceGradient ref;
  buildReferenceGradient(p.scene, p.ps, p.sol, p.tl, p.kernel, ref);
  for (Index g = 0; g < p.ps.n_real; ++g) {
    if (!p.sol.clamped[g]) continue;
    const int i = static_cast<int>(g % Patch::kNx), j = static_cast<int>(g / Patch::kNx);
    // Column i mirrors column 2 * 3 - 1 - i across the face x = 3 dx, in the same row; column
    // 0 is beyond the support (2.6 dx) of every free particle, so it needs no partner.
    const Index expected = i == 0 ? -1 : j * Patch::kNx + (2 * Patch::kClampColumns - 1 - i);
    EXPECT_EQ(ref.partner[g], expected) << "clamped particle (" << i << ", " << j << ")";
  }
  // A uniform stretch u = e X of the free part: the mirrored clamp reads F = I + e on the
  // free particles next to the face too (the odd image of u = e (X - X_face) is itself).
  const Real face = Patch::kClampColumns * Patch::kDx, e = 1e-3;
  for (Index i = 0; i < p.ps.n_real; ++i)
    if (!p.sol.clamped[i]) p.ps.x[i].x() += e * (p.sol.x0[i].x() - face);
  std::vector<Mat2> F;
  computeDeformationGradient(p.ps, p.sol, ref, F);
  for (Index i = 0; i < p.ps.n_real; ++i)
    if (!p.sol.clamped[i]) EXPECT_NEAR(F[i](0, 0), 1 + e, 1e-9) << "particle " << i;
}

TEST(ClampMirror, ReflectsAcrossTheFaceThatBordersTheBody) {
  Shape body, clamp;
  body.min = Vec2(0, 0), body.max = Vec2(0.1, 0.01);
  clamp.min = Vec2(0, -0.001), clamp.max = Vec2(0.004, 0.011);
  // Nearer the clamp's top face than its right one, but the top's image is outside the body.
  const auto m = clampMirrorPoint(clamp, body, Vec2(0.0025, 0.0095));
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->x(), 0.0055, 1e-12);
  EXPECT_NEAR(m->y(), 0.0095, 1e-12);
  // A clamp face with no material beyond it has no image: a clamp that covers the whole body.
  Shape whole = clamp;
  whole.max = Vec2(0.2, 0.011);
  EXPECT_FALSE(clampMirrorPoint(whole, body, Vec2(0.0025, 0.0095)).has_value());
}

TEST(SceneFormulation, ParsedAndRefusedInAFluid) {
  using nlohmann::json;
  const json solid_only = json::parse(R"({"fluid": null, "domain": {"left": {"type": "wall"},
      "right": {"type": "symmetry"}}, "bodies": [{"name": "leaflet", "kind": "elastic",
      "shape": {"type": "rectangle", "min": [0.01, 0.0], "max": [0.0105, 0.019]},
      "clamp": {"type": "rectangle", "min": [0.0095, -0.002], "max": [0.011, 0.0005]},
      "material": {"poisson_ratio": 0.45, "formulation": "total_lagrangian"}}]})");
  const Scene s = loadScene(solid_only);
  EXPECT_EQ(s.bodies[0].material->formulation, Material::Formulation::total_lagrangian);
  EXPECT_NO_THROW(checkRunnable(s));
  EXPECT_EQ(loadScene(json::object()).bodies[0].material->formulation,
            Material::Formulation::updated_lagrangian);
  json in_fluid = json::parse(
      R"({"bodies": [{"name": "leaflet", "kind": "elastic", "shape": {"type": "rectangle",
      "min": [0.01, 0.0], "max": [0.0105, 0.019]}, "material": {"formulation":
      "total_lagrangian"}}]})");
  try {
    checkRunnable(loadScene(in_fluid));
    FAIL() << "checkRunnable accepted a total-Lagrangian body in a fluid";
  } catch (const SceneError& e) {
    bool found = false;
    for (const auto& pr : e.problems())
      found |= pr.pointer == "/bodies/0/material/formulation" && pr.rule == "not_supported";
    EXPECT_TRUE(found);
  }
}

}  // namespace
}  // namespace mitralsph
