// A cantilever under a uniform body force, brought to rest by method.damping (issue 3): the
// plate of Gray et al. (tests/validation/plate_run.hpp) at rest, g = 1 m/s^2 downwards,
// damping 2 omega_1 = 50 1/s (critical for the first mode), run to t = 0.5 s (12 time
// constants 1/omega_1). Euler-Bernoulli in plane strain (validation.md):
//   delta = q L^4 / (8 E' I),  q = rho g H,  I = H^3 / 12,  E' = E / (1 - nu^2)  (2.526 mm);
// the tip deflection is the mean displacement of the free end's column. Issue 3 asks for 3%.
//
// MITRALSPH_SOLID_FORMULATION (default total_lagrangian) runs the same case with another
// material.formulation, for the README's comparison: the updated-Lagrangian solid sags
// +14.2% at H/dx = 10 and fails this test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "validation/plate_run.hpp"

namespace mitralsph::validation {
namespace {

using namespace plate;

std::string cantileverFormulation() {
  const char* s = std::getenv("MITRALSPH_SOLID_FORMULATION");
  return s && *s ? s : "total_lagrangian";
}

// Measured with total_lagrangian at H/dx = 10: +1.4%. Euler-Bernoulli leaves out the shear
// compliance of the 2D solid (Timoshenko, kappa = 5/6: +E' H^2 / (3 kappa G L^2) = +1.3%).
TEST(Cantilever, StaticTipDeflectionMatchesEulerBernoulli) {
  PlateCase c;
  c.v_f = 0;
  c.g = 1;
  c.damping = 50;
  c.end = 0.5;
  c.output_interval = 0.01;
  c.formulation = cantileverFormulation();
  const PlateRun r = runPlate(c);
  ASSERT_EQ(r.summary.outcome, RunSummary::Outcome::finished)
      << (r.summary.diagnosis ? r.summary.diagnosis->message : "");
  ASSERT_GE(r.tip.size(), 7u);
  const double Ep = kE / (1 - kNu * kNu);
  const double theory = 1.5 * kRho * c.g * std::pow(kL, 4) / (Ep * kH * kH);
  const double tip = -r.tip.back();
  const double settled = std::abs(r.tip.back() - r.tip[r.tip.size() - 6]) / theory;  // 0.05 s
  const double err = tip / theory - 1;
  std::printf(
      "[cantilever, %s] H/dx = %d: %ld particles, %ld steps, %.1f s wall; tip deflection "
      "%.4e m, Euler-Bernoulli (plane strain) %.4e m, error %+.2f%% (bound 3%%); change over "
      "the last 0.05 s %.3f%%\n",
      c.formulation.c_str(), c.h_over_dx, r.particles, r.summary.steps, r.wall_s, tip, theory,
      100 * err, 100 * settled);
  EXPECT_LT(settled, 0.002);
  EXPECT_LT(std::abs(err), 0.03);
}

}  // namespace
}  // namespace mitralsph::validation
