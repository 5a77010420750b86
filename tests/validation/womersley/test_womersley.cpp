// Womersley pulsatile channel flow (../shared/reference/validation.md): a periodic channel of
// gap L = 2a = 1e-3 m between no-slip walls, nu = 1e-6 m^2/s, driven from rest by the body
// force f(t) = f0 sin(w t), f0 = 2e-3 m/s^2, period T = 0.1 s: Womersley number
// alpha = a sqrt(w / nu) = 3.96. The fluid particles' u(y) against the exact start-up solution
// (an eigenfunction series, analytic.hpp) at 8 phases of the second period.
// Tolerance: L2 error < 2% of the velocity amplitude at every phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "validation/analytic.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kL = 1e-3, kNu = 1e-6, kRho = 1000, kF0 = 2e-3, kT = 0.1;
constexpr double kTolerance = 0.02;
const double kW = 2 * std::numbers::pi / kT;

// The periodic solution's largest velocity amplitude over the gap (the Womersley profile
// overshoots near the walls at larger alpha, so take the maximum, not the centre value).
double amplitude() {
  double a = 0;
  for (int i = 0; i <= 1000; ++i)
    a = std::max(a, analytic::womersleyAmplitude(i * kL / 1000, kF0, kW, kNu, kL));
  return a;
}

TEST(WomersleyReference, StartUpSeriesBecomesThePeriodicSolution) {
  // After 30 periods the start-up transient (slowest decay rate nu (pi/L)^2 = 9.9 /s) is
  // e^-30 of its size, so the series must equal the closed-form periodic profile.
  const double U = amplitude();
  const double alpha = kL / 2 * std::sqrt(kW / kNu);
  double worst = 0;
  for (int k = 0; k < 8; ++k) {
    const double t = 30 * kT + k * kT / 8;
    for (int i = 0; i <= 50; ++i) {
      const double y = i * kL / 50;
      worst = std::max(worst, std::abs(analytic::womersleyStartup(y, t, kF0, kW, kNu, kL) -
                                       analytic::womersleyPeriodic(y, t, kF0, kW, kNu, kL)));
    }
  }
  std::printf(
      "alpha = %.3f, velocity amplitude %.4e m/s; series vs periodic formula after 30 "
      "periods: max difference %.2e of the amplitude\n",
      alpha, U, worst / U);
  EXPECT_LT(worst, 1e-6 * U);
  // From rest, and no slip at both walls at all times.
  for (int i = 0; i <= 10; ++i)
    EXPECT_NEAR(analytic::womersleyStartup(i * kL / 10, 0.0, kF0, kW, kNu, kL), 0, 1e-9 * U);
  for (double t : {0.01, 0.037, 0.15})
    for (double y : {0.0, kL})
      EXPECT_NEAR(analytic::womersleyStartup(y, t, kF0, kW, kNu, kL), 0, 1e-6 * U);
  // Early on the flow is a uniform plug accelerated by the force: u ~ f0 w t^2 / 2 mid-gap.
  const double t = 1e-3;
  EXPECT_NEAR(analytic::womersleyStartup(kL / 2, t, kF0, kW, kNu, kL), kF0 * kW * t * t / 2,
              1e-3 * kF0 * kW * t * t / 2);
}

TEST(Womersley, ProfileThroughTheSecondPeriod) {
  const int across = 40;
  const nlohmann::json scene = periodicChannel(
      kL, across, kRho, kNu * kRho,
      {{"amplitude", {kF0, 0.0}}, {"mean", {0.0, 0.0}}, {"waveform", "sine"}, {"period", kT}},
      2 * kT, kT / 8);
  const ChannelRun run = runChannel(scene, "womersley_" + std::to_string(across));
  ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished)
      << (run.summary.diagnosis ? run.summary.diagnosis->message : "");
  const double U = amplitude();
  double worst = 0;
  for (int k = 1; k <= 8; ++k) {
    const double t = kT + k * kT / 8;
    const FluidFrame& f = frameAt(run, t);
    ASSERT_EQ(static_cast<int>(f.u.size()), across * 10);
    double s2 = 0, umax_sph = 0, umax_ref = 0;
    for (std::size_t i = 0; i < f.u.size(); ++i) {
      const double ref = analytic::womersleyStartup(f.y[i], t, kF0, kW, kNu, kL);
      s2 += (f.u[i] - ref) * (f.u[i] - ref);
      umax_sph = std::max(umax_sph, std::abs(f.u[i]));
      umax_ref = std::max(umax_ref, std::abs(ref));
    }
    const double l2 = std::sqrt(s2 / f.u.size()) / U;
    worst = std::max(worst, l2);
    std::printf(
        "[womersley %d across] phase %d/8 (t = %.4f s): L2 error / amplitude = %.3f%% "
        "(tolerance %.0f%%), max |u| %.4e (exact %.4e) m/s\n",
        across, k, t, 100 * l2, 100 * kTolerance, umax_sph, umax_ref);
    RecordProperty("l2_error_phase" + std::to_string(k), std::to_string(l2));
    EXPECT_LT(l2, kTolerance) << "phase " << k << "/8";
  }
  std::printf("[womersley %d across] worst phase: %.3f%% of the amplitude %.4e m/s\n", across,
              100 * worst, U);
}

}  // namespace
}  // namespace mitralsph::validation
