// Plane Poiseuille start-up flow (Morris, Fox & Zhu 1997; ../shared/reference/validation.md):
// gap L = 1e-3 m, nu = 1e-6 m^2/s, rho = 1000, body force F = 2e-4 m/s^2, periodic channel of
// length 10 dx between no-slip walls. The fluid particles' u(y) against the analytic series
// at t = 0.0225, 0.045, 0.1125 s.
// Tolerances: L2 error / u_max(steady) < 1% at 40 particles across, centre-line u / u_max
// within 0.01 of the published 0.1786, 0.3388, 0.6600, and the error falls from 20 to 40
// across.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "validation/analytic.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kL = 1e-3, kNu = 1e-6, kRho = 1000, kF = 2e-4;
constexpr double kTimes[] = {0.0225, 0.045, 0.1125};
constexpr double kPublished[] = {0.1786, 0.3388, 0.6600};  // centre-line u / u_max
constexpr double kL2Tolerance = 0.01;
constexpr double kCentreTolerance = 0.01;

double uMax() {
  return analytic::poiseuilleMax(kF, kNu, kL);
}

struct Errors {
  double l2 = 0;      // sqrt(mean (u - u_exact)^2) / u_max
  double centre = 0;  // mean u of the particles within 3/4 dx of the centre line, / u_max
  double max_v = 0;   // max |v| / u_max (the flow is along x)
  int fluid = 0;
};

Errors measure(const FluidFrame& f, double t, int across) {
  const double dx = kL / across;
  Errors e;
  double s2 = 0, sc = 0;
  int nc = 0;
  for (std::size_t i = 0; i < f.u.size(); ++i) {
    const double d = f.u[i] - analytic::poiseuille(f.y[i], t, kF, kNu, kL);
    s2 += d * d;
    if (std::abs(f.y[i] - kL / 2) < 0.75 * dx) sc += f.u[i], ++nc;
    e.max_v = std::max(e.max_v, std::abs(f.v[i]) / uMax());
  }
  e.fluid = static_cast<int>(f.u.size());
  e.l2 = f.u.empty() ? 1e9 : std::sqrt(s2 / f.u.size()) / uMax();
  e.centre = nc ? sc / nc / uMax() : -1;
  return e;
}

// One run per resolution per process (the two tests below share the 40-across run when run
// in one process).
const ChannelRun& poiseuilleRun(int across) {
  static std::map<int, ChannelRun> runs;
  auto it = runs.find(across);
  if (it != runs.end()) return it->second;
  const nlohmann::json scene =
      periodicChannel(kL, across, kRho, kNu * kRho,
                      {{"amplitude", {kF, 0.0}}, {"waveform", "constant"}}, 0.1125, 0.0225);
  return runs[across] = runChannel(scene, "poiseuille_" + std::to_string(across));
}

TEST(PoiseuilleReference, SeriesMatchesPublishedCentreLineValues) {
  // The reference itself against Morris et al.'s numbers, and its steady limit.
  for (int k = 0; k < 3; ++k) {
    const double c = analytic::poiseuille(kL / 2, kTimes[k], kF, kNu, kL) / uMax();
    std::printf("series centre line at t = %.4f s: u/u_max = %.5f (published %.4f)\n", kTimes[k], c,
                kPublished[k]);
    EXPECT_NEAR(c, kPublished[k], 5e-4);
  }
  EXPECT_NEAR(analytic::poiseuille(kL / 2, 100.0, kF, kNu, kL) / uMax(), 1.0, 1e-12);
  EXPECT_NEAR(analytic::poiseuille(kL / 4, 0.0, kF, kNu, kL) / uMax(), 0.0, 2e-6);
  EXPECT_NEAR(analytic::poiseuille(0.0, 0.01, kF, kNu, kL), 0.0, 1e-15);
}

TEST(Poiseuille, StartUpProfileAt40Across) {
  const int across = 40;
  const ChannelRun& run = poiseuilleRun(across);
  ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished)
      << (run.summary.diagnosis ? run.summary.diagnosis->message : "");
  for (int k = 0; k < 3; ++k) {
    const FluidFrame& f = frameAt(run, kTimes[k]);
    const Errors e = measure(f, kTimes[k], across);
    std::printf(
        "[poiseuille %d across] t = %.4f s: L2 error / u_max = %.4f%% (tolerance %.0f%%), "
        "centre line u/u_max = %.4f (published %.4f, |diff| %.4f, tolerance %.2f), max |v|/u_max "
        "= %.2e, %d fluid particles\n",
        across, kTimes[k], 100 * e.l2, 100 * kL2Tolerance, e.centre, kPublished[k],
        std::abs(e.centre - kPublished[k]), kCentreTolerance, e.max_v, e.fluid);
    RecordProperty("l2_error_t" + std::to_string(k), std::to_string(e.l2));
    EXPECT_EQ(e.fluid, across * 10);
    EXPECT_LT(e.l2, kL2Tolerance) << "t = " << kTimes[k];
    EXPECT_NEAR(e.centre, kPublished[k], kCentreTolerance) << "t = " << kTimes[k];
  }
}

TEST(Poiseuille, ErrorFallsWithResolution) {
  double err[2] = {0, 0};
  const int res[2] = {20, 40};
  for (int r = 0; r < 2; ++r) {
    const ChannelRun& run = poiseuilleRun(res[r]);
    ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished);
    err[r] = measure(frameAt(run, 0.1125), 0.1125, res[r]).l2;
  }
  std::printf(
      "[poiseuille] L2 error / u_max at t = 0.1125 s: %.4f%% at 20 across, %.4f%% at 40 "
      "across (observed order %.2f)\n",
      100 * err[0], 100 * err[1], std::log(err[0] / err[1]) / std::log(2.0));
  EXPECT_LT(err[1], err[0]);
}

}  // namespace
}  // namespace mitralsph::validation
