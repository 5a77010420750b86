// Oscillating elastic plate (Gray, Monaghan & Swift, Comput. Methods Appl. Mech. Eng. 190,
// 2001; validation.md "Oscillating elastic plate"): a cantilever L = 0.2 m, H = 0.02 m,
// E = 2e6 Pa, nu = 0.3975, rho = 1000, clamped over 4 dx at its root, set in motion with the
// first bending mode's velocity profile. Thin-plate theory gives T = 0.2541 s.
//
// MITRALSPH_PLATE_H_OVER_DX (default 10) changes the resolution of the period test, for the
// convergence benchmark (tests/bench/oscillating_plate.py), which reads its PLATE_RESULT line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "validation/plate_run.hpp"

namespace mitralsph::validation {
namespace {

using namespace plate;

// Times where the tip crosses zero (linear interpolation) and the extreme of each half swing.
struct Swings {
  std::vector<double> crossings, peaks;
};
Swings swings(const PlateRun& r) {
  Swings s;
  double peak = 0;
  for (std::size_t k = 1; k < r.tip.size(); ++k) {
    const double a = r.tip[k - 1], b = r.tip[k];
    if (std::abs(b) > std::abs(peak)) peak = b;
    if ((a < 0 && b >= 0) || (a > 0 && b <= 0)) {
      s.crossings.push_back(r.t[k - 1] + (r.t[k] - r.t[k - 1]) * a / (a - b));
      s.peaks.push_back(std::abs(peak));
      peak = 0;
    }
  }
  return s;
}

// Run length in periods: 1.8 by default (three zero crossings); MITRALSPH_PLATE_PERIODS
// lengthens it for coarse resolutions, whose period is longer (the benchmark passes 2.5).
double platePeriods() {
  const char* s = std::getenv("MITRALSPH_PLATE_PERIODS");
  return s && std::atof(s) > 0 ? std::atof(s) : 1.8;
}

int plateResolution() {
  const char* s = std::getenv("MITRALSPH_PLATE_H_OVER_DX");
  return s && std::atoi(s) > 0 ? std::atoi(s) : 10;
}

struct PlateSwing {
  double period = 0, period_err = 0, decay = 0, amp = 0, min_clump = 0;
};

// Runs the plate at V_f = 0.01 and measures its period (zero crossings k and k + 2, averaged
// over all such pairs) and its amplitude decay per period (half-swing peaks a period apart);
// prints both against theory and checks the written tip series.
PlateSwing swingPlate(const std::string& formulation) {
  const int res = plateResolution();
  PlateCase c;
  c.h_over_dx = res;
  c.end = platePeriods() * kPeriod;
  c.formulation = formulation;
  const PlateRun r = runPlate(c);
  PlateSwing out;
  EXPECT_EQ(r.summary.outcome, RunSummary::Outcome::finished)
      << (r.summary.diagnosis ? r.summary.diagnosis->message : "");
  const Swings s = swings(r);
  EXPECT_GE(s.crossings.size(), 3u) << "the tip did not oscillate";
  if (s.crossings.size() < 3) return out;
  int m = 0;
  for (std::size_t k = 0; k + 2 < s.crossings.size(); ++k, ++m)
    out.period += s.crossings[k + 2] - s.crossings[k];
  out.period /= m;
  // Peaks of half swings (the first is the initial upswing); compare swings a period apart.
  int nd = 0;
  for (std::size_t k = 0; k + 2 < s.peaks.size(); ++k, ++nd)
    out.decay += 1 - s.peaks[k + 2] / s.peaks[k];
  out.decay = nd ? out.decay / nd : 0;
  out.amp = *std::max_element(s.peaks.begin(), s.peaks.end());
  out.period_err = out.period / kPeriod - 1;
  out.min_clump = *std::min_element(r.clump.begin(), r.clump.end());
  std::printf(
      "Oscillating plate (%s) H/dx = %d: %ld particles, %ld steps, %.1f s wall; period %.4f s "
      "(theory %.4f, error %+.2f%%), amplitude %.4f m (theory ~%.4f), decay per period %.2f%%, "
      "min pair distance %.2f dx\n",
      formulation.c_str(), res, r.particles, r.summary.steps, r.wall_s, out.period, kPeriod,
      100 * out.period_err, out.amp, 0.0231, 100 * out.decay, out.min_clump);
  std::printf(
      "PLATE_RESULT {\"formulation\": \"%s\", \"h_over_dx\": %d, \"particles\": %ld, "
      "\"steps\": %ld, \"wall_s\": %.3f, \"period\": %.6f, \"period_error\": %.6f, "
      "\"amplitude\": %.6f, \"decay_per_period\": %.6f, \"min_pair_distance_dx\": %.4f}\n",
      formulation.c_str(), res, r.particles, r.summary.steps, r.wall_s, out.period, out.period_err,
      out.amp, out.decay, out.min_clump);
  // /bodies/plate/tip follows the free end's corner particle (farthest from the clamp; ties to
  // the smallest id): its deflection is the free end column's within 5% of the amplitude.
  EXPECT_EQ(r.tip_series.size(), 2 * r.t.size());
  for (std::size_t k = 0; k < r.t.size() && r.tip_series.size() == 2 * r.t.size(); ++k)
    EXPECT_NEAR(r.tip_series[2 * k + 1] - r.tip_series[1], r.tip[k], 0.05 * out.amp)
        << "frame " << k;
  return out;
}

// The paper's updated-Lagrangian solid: it oscillates, stays regular (no clumping: min pair
// distance above 0.6 dx) and keeps its amplitude (decay < 2%), but its period is long:
// measured at H/dx = 10, +7.7% (0.2737 s), outside issue 3's 3%. The first-order kernel
// correction under-reads the surface layers' bending strain (README, "Elastic solid"); the
// total-Lagrangian test below meets the 3%. The period is printed, not asserted.
TEST(OscillatingPlate, OscillatesRegularlyAndKeepsItsAmplitude) {
  const PlateSwing s = swingPlate("updated_lagrangian");
  std::printf(
      "[oscillating plate, updated_lagrangian] period error %+.2f%% (issue 3 target: "
      "within 3%%; %s), decay per period %.2f%%\n",
      100 * s.period_err, std::abs(s.period_err) < 0.03 ? "met" : "not met", 100 * s.decay);
  EXPECT_LT(s.decay, 0.02);
  EXPECT_GT(s.min_clump, 0.6);
}

// Issue 3's criteria, with material.formulation "total_lagrangian" (second-order reference
// gradient, clamp on its face): period within 3% of thin-plate theory at H/dx = 10 and an
// amplitude decay below 2% per period. Measured: +1.3%, decay 0.1%. Thin-plate theory is not
// the 2D solid's exact period (Timoshenko's shear and rotary inertia add ~1%); the
// standalone replica (tests/bench/plate_error_sources.cpp) gives +3.1 / +1.3 / +0.7% at
// H/dx = 5 / 10 / 20.
TEST(OscillatingPlate, TotalLagrangianPeriodWithin3PercentOfThinPlateTheory) {
  const PlateSwing s = swingPlate("total_lagrangian");
  std::printf(
      "[oscillating plate, total_lagrangian] period error %+.2f%% (bound 3%%), decay "
      "per period %.2f%% (bound 2%%)\n",
      100 * s.period_err, 100 * s.decay);
  EXPECT_LT(std::abs(s.period_err), 0.03);
  EXPECT_LT(s.decay, 0.02);
  EXPECT_GT(s.min_clump, 0.6);
}

// The tensile instability of the updated-Lagrangian solid (Monaghan 2000; Gray et al. 2001):
// the plate swung hard (V_f = 0.05, amplitude ~0.12 m, its root in strong tension) for one
// period at H/dx = 5. Clumping indicator: the smallest distance between two particles of the
// plate over all frames, in lattice spacings (1 at the start). Without artificial stress
// (material.artificial_stress 0) the particles pair up (measured 0.37 dx) or the run stops with
// a diagnosis; with the default epsilon = 0.3 the lattice stays regular (measured 0.85 dx).
TEST(OscillatingPlate, ClumpsWithoutArtificialStressAndStaysRegularWithIt) {
  PlateCase c;
  c.h_over_dx = 5;
  c.v_f = 0.05;
  c.end = kPeriod;
  c.eps = 0;
  const PlateRun bare = runPlate(c);
  c.eps = 0.3;
  const PlateRun guarded = runPlate(c);
  auto minimum = [](const PlateRun& r) {
    return r.clump.empty() ? 0.0 : *std::min_element(r.clump.begin(), r.clump.end());
  };
  const bool bare_stopped = bare.summary.outcome == RunSummary::Outcome::diverged;
  std::printf(
      "[tensile instability] H/dx = 5, V_f = 0.05, one period: min pair distance "
      "%.2f dx without artificial stress%s, %.2f dx with epsilon = 0.3 (clumped below "
      "0.5, regular above 0.6)\n",
      minimum(bare), bare_stopped ? " (run stopped with a diagnosis)" : "", minimum(guarded));
  if (bare_stopped) {
    ASSERT_TRUE(bare.summary.diagnosis.has_value());
    std::printf("  diagnosis: %s\n", bare.summary.diagnosis->message.c_str());
  } else {
    EXPECT_EQ(bare.summary.outcome, RunSummary::Outcome::finished);
    EXPECT_LT(minimum(bare), 0.5);
  }
  ASSERT_EQ(guarded.summary.outcome, RunSummary::Outcome::finished)
      << (guarded.summary.diagnosis ? guarded.summary.diagnosis->message : "");
  EXPECT_GT(minimum(guarded), 0.6);
}

}  // namespace
}  // namespace mitralsph::validation
