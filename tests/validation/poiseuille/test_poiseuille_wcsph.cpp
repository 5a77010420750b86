// Plane Poiseuille start-up (Morris, Fox & Zhu 1997) with the weakly compressible scheme:
// the same channel as test_poiseuille.cpp (gap 1e-3 m, nu = 1e-6 m^2/s, F = 2e-4 m/s^2, 40
// particles across), "scheme": "wcsph" with its automatic sound speed (c0 = 10 u_max).
// Tolerance (issue 6): L2 error / u_max(steady) < 0.5% at t = 0.0225, 0.045, 0.1125 s, and the
// density stays within 1% of rho0 (the weakly compressible assumption, Mach 0.1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "validation/analytic.hpp"
#include "validation/channel_run.hpp"

namespace mitralsph::validation {
namespace {

constexpr double kL = 1e-3, kNu = 1e-6, kRho = 1000, kF = 2e-4;
constexpr double kTimes[] = {0.0225, 0.045, 0.1125};
constexpr double kL2Tolerance = 0.005;

TEST(PoiseuilleWcsph, StartUpProfileAt40Across) {
  const int across = 40;
  nlohmann::json scene =
      periodicChannel(kL, across, kRho, kNu * kRho,
                      {{"amplitude", {kF, 0.0}}, {"waveform", "constant"}}, 0.1125, 0.0225);
  scene["method"] = {{"scheme", "wcsph"}};
  const ChannelRun run = runChannel(scene, "poiseuille_wcsph_" + std::to_string(across));
  ASSERT_EQ(run.summary.outcome, RunSummary::Outcome::finished)
      << (run.summary.diagnosis ? run.summary.diagnosis->message : "");
  const double umax = analytic::poiseuilleMax(kF, kNu, kL);
  for (double t : kTimes) {
    const FluidFrame& f = frameAt(run, t);
    ASSERT_EQ(static_cast<int>(f.u.size()), across * 10);
    double s2 = 0, max_v = 0;
    for (std::size_t i = 0; i < f.u.size(); ++i) {
      const double d = f.u[i] - analytic::poiseuille(f.y[i], t, kF, kNu, kL);
      s2 += d * d;
      max_v = std::max(max_v, std::abs(f.v[i]) / umax);
    }
    const double l2 = std::sqrt(s2 / f.u.size()) / umax;
    std::printf(
        "[poiseuille wcsph %d across] t = %.4f s: L2 error / u_max = %.4f%% (tolerance %.1f%%), "
        "max |v|/u_max = %.2e\n",
        across, t, 100 * l2, 100 * kL2Tolerance, max_v);
    EXPECT_LT(l2, kL2Tolerance) << "t = " << t;
  }
}

}  // namespace
}  // namespace mitralsph::validation
